#include "stats.hpp"

#include <cmath>
#include <stdexcept>

namespace vt {

std::vector<double> BlockSums::totals() const {
    std::vector<double> t(k_, 0.0);
    for (std::size_t b = 0; b < blocks(); ++b)
        for (std::size_t c = 0; c < k_; ++c) t[c] += block(b)[c];
    return t;
}

std::vector<Estimate> jackknife(const BlockSums& sums, std::size_t outputs, const BlockStatistic& stat) {
    const std::size_t B = sums.blocks(), K = sums.components();
    const std::vector<double> total = sums.totals();
    std::vector<double> full(outputs), rest(K), theta(B * outputs);
    stat(total.data(), full.data());
    std::vector<Estimate> out(outputs);
    for (std::size_t m = 0; m < outputs; ++m) out[m].value = full[m];
    if (B < 2) return out;
    for (std::size_t b = 0; b < B; ++b) {
        for (std::size_t c = 0; c < K; ++c) rest[c] = total[c] - sums.block(b)[c];
        stat(rest.data(), theta.data() + b * outputs);
    }
    for (std::size_t m = 0; m < outputs; ++m) {
        double mean = 0;
        bool finite = true;
        for (std::size_t b = 0; b < B; ++b) {
            const double t = theta[b * outputs + m];
            finite = finite && std::isfinite(t);
            mean += t;
        }
        if (!finite) continue;  // error stays nan
        mean /= static_cast<double>(B);
        double ss = 0;
        for (std::size_t b = 0; b < B; ++b) {
            const double d = theta[b * outputs + m] - mean;
            ss += d * d;
        }
        out[m].error = std::sqrt(static_cast<double>(B - 1) / static_cast<double>(B) * ss);
    }
    return out;
}

Estimate jackknife_ratio(const std::vector<double>& num, const std::vector<double>& den) {
    if (num.size() != den.size()) throw std::logic_error("jackknife_ratio: num and den differ in length");
    BlockSums sums(2);
    for (std::size_t b = 0; b < num.size(); ++b) {
        const double v[2] = {num[b], den[b]};
        sums.add_block(v);
    }
    return jackknife(sums, 1, [](const double* t, double* out) {
        out[0] = t[1] != 0 ? t[0] / t[1] : std::numeric_limits<double>::quiet_NaN();
    })[0];
}

double quadrature(double a, double b) { return std::hypot(a, b); }

}  // namespace vt
