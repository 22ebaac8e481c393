#include "dem/neighbours.hpp"

#include <algorithm>
#include <cmath>

namespace vt {

void Neighbours::configure(std::size_t n, double cutoff, double skin, double width, bool history) {
    n_ = n;
    reach_ = cutoff + skin;
    half_skin2_ = (skin / 2) * (skin / 2);
    width_ = width;
    columns_ = std::max(1, static_cast<int>(std::floor(width / reach_)));
    history_ = history;
    builds_ = 0;
    x0_.assign(n, 0);
    y0_.assign(n, 0);
    order_.resize(n);
    for (std::size_t k = 0; k < n; ++k) order_[k] = static_cast<std::uint32_t>(k);
    column_of_.assign(n, 0);
    column_start_.assign(columns_ + 1, 0);
    // A disk has at most ~6 near neighbours at contact; reserve for a
    // generous skin so that the step loop does not allocate.
    first_.reserve(12 * n);
    second_.reserve(12 * n);
    if (history_) {
        xi_.reserve(12 * n);
        old_start_.assign(n + 1, 0);
        old_partner_.reserve(12 * n);
        old_xi_.reserve(12 * n);
    }
    first_.clear();
    second_.clear();
    xi_.clear();
}

std::size_t Neighbours::update(const double* x, const double* y) {
    // Counts the disks that moved more than skin/2; `!(a <= b)` so that a
    // NaN position counts too and forces the build that reports it. (A
    // running std::max would drop the NaN: max(worst, NaN) is worst.)
    std::size_t moved = 0;
    for (std::size_t k = 0; k < n_; ++k) {
        const double dx = x[k] - x0_[k], dy = y[k] - y0_[k];
        moved += !(dx * dx + dy * dy <= half_skin2_);
    }
    if (moved > 0 || builds_ == 0) return build(x, y);
    return all_finite;
}

void Neighbours::sort_into_columns(const double* x, const double* y) {
    const double cw = width_ / columns_;
    for (std::size_t k = 0; k < n_; ++k) {
        int c = static_cast<int>(std::floor(x[k] / cw));
        column_of_[k] = std::clamp(c, 0, columns_ - 1);
    }
    auto less = [&](std::uint32_t a, std::uint32_t b) {
        return column_of_[a] != column_of_[b] ? column_of_[a] < column_of_[b] : y[a] < y[b];
    };
    // Insertion sort: the previous order is nearly right.
    for (std::size_t p = 1; p < n_; ++p) {
        std::uint32_t v = order_[p];
        std::size_t q = p;
        while (q > 0 && less(v, order_[q - 1])) {
            order_[q] = order_[q - 1];
            --q;
        }
        order_[q] = v;
    }
    std::fill(column_start_.begin(), column_start_.end(), 0);
    for (std::size_t k = 0; k < n_; ++k) ++column_start_[column_of_[k] + 1];
    for (int c = 0; c < columns_; ++c) column_start_[c + 1] += column_start_[c];
}

void Neighbours::add_pairs(std::size_t a0, std::size_t a1, std::size_t b0, std::size_t b1, bool same,
                           const double* x, const double* y) {
    const double r2 = reach_ * reach_;
    std::size_t lo = b0;
    for (std::size_t a = a0; a < a1; ++a) {
        const std::uint32_t i = order_[a];
        const double ylo = y[i] - reach_, yhi = y[i] + reach_;
        std::size_t b = same ? a + 1 : lo;
        if (!same) {
            while (lo < b1 && y[order_[lo]] < ylo) ++lo;
            b = lo;
        }
        for (; b < b1 && y[order_[b]] < yhi; ++b) {
            const std::uint32_t j = order_[b];
            const double dx = x[j] - x[i], dy = y[j] - y[i];
            if (dx * dx + dy * dy < r2) {
                first_.push_back(std::min(i, j));
                second_.push_back(std::max(i, j));
            }
        }
    }
}

void Neighbours::carry_history() {
    // Index the old contacts with xi != 0 by their first disk (counting sort).
    std::fill(old_start_.begin(), old_start_.end(), 0);
    std::size_t kept = 0;
    for (std::size_t p = 0; p < first_.size(); ++p)
        if (xi_[p] != 0) {
            ++old_start_[first_[p] + 1];
            ++kept;
        }
    for (std::size_t k = 0; k < n_; ++k) old_start_[k + 1] += old_start_[k];
    old_partner_.resize(kept);
    old_xi_.resize(kept);
    // Fill using old_start_ as cursors, then shift back.
    for (std::size_t p = 0; p < first_.size(); ++p)
        if (xi_[p] != 0) {
            std::uint32_t slot = old_start_[first_[p]]++;
            old_partner_[slot] = second_[p];
            old_xi_[slot] = xi_[p];
        }
    for (std::size_t k = n_; k > 0; --k) old_start_[k] = old_start_[k - 1];
    old_start_[0] = 0;
}

std::size_t Neighbours::build(const double* x, const double* y) {
    for (std::size_t k = 0; k < n_; ++k)
        if (!std::isfinite(x[k]) || !std::isfinite(y[k])) return k;
    ++builds_;
    if (history_) carry_history();
    first_.clear();
    second_.clear();
    sort_into_columns(x, y);
    for (int c = 0; c < columns_; ++c) {
        add_pairs(column_start_[c], column_start_[c + 1], column_start_[c], column_start_[c + 1], true, x, y);
        if (c + 1 < columns_)
            add_pairs(column_start_[c], column_start_[c + 1], column_start_[c + 1], column_start_[c + 2], false, x, y);
    }
    if (history_) {
        xi_.assign(first_.size(), 0);
        for (std::size_t p = 0; p < first_.size(); ++p)
            for (std::uint32_t q = old_start_[first_[p]]; q < old_start_[first_[p] + 1]; ++q)
                if (old_partner_[q] == second_[p]) {
                    xi_[p] = old_xi_[q];
                    break;
                }
    }
    std::copy(x, x + n_, x0_.begin());
    std::copy(y, y + n_, y0_.begin());
    return all_finite;
}

}  // namespace vt
