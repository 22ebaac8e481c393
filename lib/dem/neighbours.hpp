#pragma once
// Verlet neighbour list for disks in a vessel of fixed width: every pair
// closer than cutoff + skin at the last build, rebuilt when some disk has
// moved more than skin/2 since. The build sorts disks into columns of width
// >= cutoff + skin and by height within a column (an insertion sort on the
// previous order, nearly sorted, so O(N)), then sweeps each column against
// itself and its right neighbour: O(N) per build, no allocation once the
// buffers have grown to the bed's size.
//
// With friction each pair carries its tangential displacement xi, handed
// over to the same pair in the rebuilt list.
#include <cstdint>
#include <vector>

namespace vt {

class Neighbours {
public:
    // n disks; cutoff = the largest contact distance (2 r_max); width of the
    // vessel; history: keep xi across rebuilds.
    void configure(std::size_t n, double cutoff, double skin, double width, bool history);

    static constexpr std::size_t all_finite = static_cast<std::size_t>(-1);
    // Rebuilds when needed (a non-finite position always asks for one).
    // Returns the index of a disk with a non-finite position, or all_finite.
    std::size_t update(const double* x, const double* y);
    // Builds the list; same return value as update().
    std::size_t build(const double* x, const double* y);
    std::int64_t builds() const { return builds_; }

    std::size_t pairs() const { return first_.size(); }
    const std::uint32_t* first() const { return first_.data(); }
    const std::uint32_t* second() const { return second_.data(); }
    double* xi() { return xi_.data(); }
    const double* xi() const { return xi_.data(); }

private:
    void sort_into_columns(const double* x, const double* y);
    void add_pairs(std::size_t a0, std::size_t a1, std::size_t b0, std::size_t b1, bool same,
                   const double* x, const double* y);
    void carry_history();

    std::size_t n_ = 0;
    double reach_ = 0, half_skin2_ = 0, width_ = 0;
    int columns_ = 1;
    bool history_ = false;
    std::int64_t builds_ = 0;
    std::vector<std::uint32_t> first_, second_;
    std::vector<double> xi_;
    std::vector<double> x0_, y0_;                // positions at the last build
    std::vector<std::uint32_t> order_;           // disks sorted by (column, y)
    std::vector<int> column_of_;                 // column of each disk at this build
    std::vector<std::size_t> column_start_;      // ranges of order_ per column
    // History hand-over: the pairs still in contact (xi != 0) by first disk.
    std::vector<std::uint32_t> old_start_, old_partner_;
    std::vector<double> old_xi_;
};

}  // namespace vt
