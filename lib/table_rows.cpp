#include "table_rows.hpp"


#include "counts.hpp"
#include "errors.hpp"
#include "io.hpp"

namespace vt {

std::string cell_name(int i, int j) { return "(" + std::to_string(i) + "," + std::to_string(j) + ")"; }

std::string where_row(const Table& t, std::size_t r) { return t.source + ":" + std::to_string(t.line_of(r)); }

int cell_index(const Table& t, std::size_t r, std::size_t c, long long max) {
    const long long v = t.integer(r, c);
    if (v < 1 || v > max)
        throw InputError(where_row(t, r) + ": column " + t.columns[c] + ": expected a cell index in 1.." +
                         std::to_string(max) + ", found " + std::to_string(v));
    return static_cast<int>(v);
}

GridTable grid_table_of(const Table& t) { return {t.header, grid_of(t.header, t.source), t.source}; }

std::pair<int, int> grid_cell(const Table& t, std::size_t r, const Grid& g) {
    return {cell_index(t, r, 0, g.nx), cell_index(t, r, 1, g.ny)};
}

std::string flag_word(const Table& t, std::size_t r, std::size_t c) {
    const std::string& s = t.rows[r][c];
    if (s.empty() || s.find(' ') != std::string::npos)
        throw InputError(where_row(t, r) + ": column " + t.columns[c] + ": expected a flag word, found '" +
                         truncate_for_message(s) + "'");
    return s;
}

void refuse_infinity(const std::string& sources, int i, int j, const std::string& column) {
    throw InputError(sources + ": cell " + cell_name(i, j) + ": " + column +
                     " overflows to infinity: the inputs' numbers are too large or too small to compute with");
}

double nonnegative_or_nan(const Table& t, std::size_t r, std::size_t c) {
    const double v = t.number(r, c);
    if (v < 0)
        throw InputError(where_row(t, r) + ": column " + t.columns[c] + ": expected a number >= 0 or nan, found " +
                         truncate_for_message(t.rows[r][c]));
    return v;
}

void require_finite_if_ok(const Table& t, std::size_t r, const std::string& flag, std::size_t first,
                          std::size_t last) {
    if (flag != "ok") return;
    for (std::size_t c = first; c < last; ++c)
        if (!std::isfinite(t.number(r, c)))
            throw InputError(where_row(t, r) + ": column " + t.columns[c] + " is " + t.rows[r][c] +
                             " but the flag is 'ok' (a value that cannot be computed carries a flag saying why)");
}

}  // namespace vt
