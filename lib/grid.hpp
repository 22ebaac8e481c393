#pragma once
// The cell grid shared by cellify (counting) and probe (forcing): square
// cells of side ell, 1-based, (1,1) bottom-left; cell (i,j) covers
// x in [(i-1)ell, i ell) and h in [(j-1)ell, j ell), where h = y - y_bottom in
// the vessel frame (default) or h = y in the lab frame. Indices are computed
// without clamping: a position outside the grid has i < 1, i > nx, j < 1 or
// j > ny, so leaving the grid counts as a move.
#include <cmath>
#include <string>

namespace vt {

struct Grid {
    double ell = 1;
    int nx = 0, ny = 0;
    bool vessel_frame = true;  // false: lab frame

    // Cell indices of a position (lab-frame y, bottom at y_bottom).
    void cell(double x, double y, double y_bottom, long& i, long& j) const {
        const double h = vessel_frame ? y - y_bottom : y;
        i = static_cast<long>(std::floor(x / ell)) + 1;
        j = static_cast<long>(std::floor(h / ell)) + 1;
    }
    bool inside(long i, long j) const { return i >= 1 && i <= nx && j >= 1 && j <= ny; }
    int cells() const { return nx * ny; }
    // 0-based linear index of an inside cell: (i-1) + nx (j-1).
    int index(long i, long j) const { return static_cast<int>((i - 1) + nx * (j - 1)); }
    std::string frame_name() const { return vessel_frame ? "vessel" : "lab"; }
    // Whether v / ell is v * (1 / ell) for every double v, so that the
    // quotient may be a multiplication: ell a power of two whose inverse is
    // a normal double, both then being one rounding of the same number (the
    // paper's ell = 1). cellify and the probe's forcing take it.
    bool inverse_exact() const {
        int exponent;
        return std::frexp(ell, &exponent) == 0.5 && std::isnormal(1 / ell);
    }
};

// Bounds on a grid, so that a hostile header or scene cannot ask for an
// absurd table or force array: cells per side, and cells in all (the paper's
// grid has 143). Checked on the long long values, before any narrowing.
inline constexpr long long max_grid_side = 100000, max_grid_cells = 1000000;
inline bool grid_size_ok(long long nx, long long ny) {
    return nx >= 1 && ny >= 1 && nx <= max_grid_side && ny <= max_grid_side && nx * ny <= max_grid_cells;
}

// A rectangle of cells, inclusive: i_min <= i <= i_max, j_min <= j <= j_max.
struct Region {
    int i_min = 0, i_max = -1, j_min = 0, j_max = -1;
    bool empty() const { return i_max < i_min || j_max < j_min; }
    bool contains(int i, int j) const { return i >= i_min && i <= i_max && j >= j_min && j <= j_max; }
};

}  // namespace vt
