// The delete-one-block jackknife (lib/stats.hpp) on cases with known answers.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "rng.hpp"
#include "stats.hpp"

using vt::Estimate;

TEST_CASE("stats: jackknife of a mean of equal blocks is the standard error s/sqrt(B)", "[stats]") {
    // For the mean the delete-one jackknife variance equals s^2 / B exactly.
    const std::vector<double> x = {1, 2, 3, 4, 5, 11}, ones(x.size(), 1.0);
    const Estimate e = vt::jackknife_ratio(x, ones);
    double mean = 0, ss = 0;
    for (double v : x) mean += v;
    mean /= x.size();
    for (double v : x) ss += (v - mean) * (v - mean);
    const double s = std::sqrt(ss / (x.size() - 1));
    CHECK(e.value == Approx(mean).epsilon(1e-14));
    CHECK(e.error == Approx(s / std::sqrt(double(x.size()))).epsilon(1e-12));
}

TEST_CASE("stats: jackknife of an exact ratio has zero error", "[stats]") {
    const std::vector<double> den = {10, 3, 7, 25}, num = {5, 1.5, 3.5, 12.5};
    const Estimate e = vt::jackknife_ratio(num, den);
    CHECK(e.value == 0.5);
    CHECK(e.error == Approx(0).margin(1e-15));
}

TEST_CASE("stats: jackknife with fewer than two blocks or an empty remainder gives a nan error", "[stats]") {
    const Estimate one = vt::jackknife_ratio({3}, {4});
    CHECK(one.value == 0.75);
    CHECK(std::isnan(one.error));
    // Deleting the only block with a denominator leaves 0/0.
    const Estimate lone = vt::jackknife_ratio({3, 0, 0}, {4, 0, 0});
    CHECK(lone.value == 0.75);
    CHECK(std::isnan(lone.error));
    const Estimate none = vt::jackknife_ratio({0, 0}, {0, 0});
    CHECK(std::isnan(none.value));
    CHECK(std::isnan(none.error));
}

TEST_CASE("stats: several outputs of one statistic match separate jackknifes", "[stats]") {
    vt::BlockSums sums(2);
    const double blocks[4][2] = {{3, 10}, {5, 12}, {2, 9}, {7, 11}};
    std::vector<double> a, b;
    for (auto& blk : blocks) {
        sums.add_block(blk);
        a.push_back(blk[0]);
        b.push_back(blk[1]);
    }
    const auto both = vt::jackknife(sums, 2, [](const double* t, double* out) {
        out[0] = t[0] / t[1];
        out[1] = t[1] / t[0];
    });
    const Estimate ab = vt::jackknife_ratio(a, b), ba = vt::jackknife_ratio(b, a);
    CHECK(both[0].value == ab.value);
    CHECK(both[0].error == Approx(ab.error).epsilon(1e-14));
    CHECK(both[1].value == ba.value);
    CHECK(both[1].error == Approx(ba.error).epsilon(1e-14));
}

TEST_CASE("stats: jackknife errors of a binomial ratio are honest", "[stats]") {
    // 2000 experiments of B = 50 blocks with random sizes; the estimate of p
    // = successes / trials, measured in units of its jackknife error, must
    // scatter with unit standard deviation: sqrt((B-1)/(B-3)) = 1.02 for a
    // t-distributed ratio with B - 1 degrees of freedom, +- 1.6% sampling noise.
    vt::Rng rng(12345);
    const double p = 0.15;
    const int experiments = 2000, B = 50;
    double sz = 0, szz = 0;
    for (int e = 0; e < experiments; ++e) {
        std::vector<double> num(B), den(B);
        for (int b = 0; b < B; ++b) {
            const int n = 20 + static_cast<int>(rng.below(80));
            int k = 0;
            for (int t = 0; t < n; ++t) k += rng.uniform() < p;
            num[b] = k;
            den[b] = n;
        }
        const Estimate est = vt::jackknife_ratio(num, den);
        const double z = (est.value - p) / est.error;
        sz += z;
        szz += z * z;
    }
    const double mean = sz / experiments, sd = std::sqrt(szz / experiments - mean * mean);
    CHECK(std::fabs(mean) < 0.1);
    CHECK(sd > 0.92);
    CHECK(sd < 1.08);
}

TEST_CASE("stats: quadrature adds independent errors", "[stats]") {
    CHECK(vt::quadrature(3, 4) == 5);
    CHECK(std::isnan(vt::quadrature(std::nan(""), 1)));
}
