#pragma once
// Error bars from the block structure of the counts: the delete-one-block
// jackknife for statistics of block sums (ratios of sums, and smooth
// functions of several sums), SPEC section 6. docs/formats/flow.md says how
// einstein uses it.
#include <cstddef>
#include <functional>
#include <limits>
#include <vector>

namespace vt {

// A value with its standard error; nan when it cannot be computed.
struct Estimate {
    double value = std::numeric_limits<double>::quiet_NaN();
    double error = std::numeric_limits<double>::quiet_NaN();
};

// Per-block sums of K components, block after block.
class BlockSums {
public:
    explicit BlockSums(std::size_t components) : k_(components) {}
    // Appends one block; `values` holds `components()` numbers.
    void add_block(const double* values) { data_.insert(data_.end(), values, values + k_); }
    std::size_t blocks() const { return k_ ? data_.size() / k_ : 0; }
    std::size_t components() const { return k_; }
    const double* block(std::size_t b) const { return data_.data() + b * k_; }
    std::vector<double> totals() const;

private:
    std::size_t k_;
    std::vector<double> data_;
};

// A statistic of the K component totals, writing its M outputs to `out`.
using BlockStatistic = std::function<void(const double* totals, double* out)>;

// Delete-one-block jackknife. value = stat(all blocks); with theta_b =
// stat(all blocks but b) and theta_. their mean,
//   error = sqrt((B - 1) / B * sum_b (theta_b - theta_.)^2).
// The error is nan when B < 2 or any theta_b of that output is not finite
// (a block whose removal leaves nothing to divide by); the value is the
// plain full-sample estimate (not bias-corrected). Returns M estimates.
std::vector<Estimate> jackknife(const BlockSums& sums, std::size_t outputs, const BlockStatistic& stat);

// The ratio sum(num) / sum(den) of block sums with its jackknife error;
// nan value when sum(den) is 0.
Estimate jackknife_ratio(const std::vector<double>& num, const std::vector<double>& den);

// sqrt(a^2 + b^2): independent errors combined.
double quadrature(double a, double b);

}  // namespace vt
