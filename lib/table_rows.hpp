#pragma once
// What the readers of the analysis tables (flow, temps, teff) share: the
// header part of a table of grid cells, and checked row values (the place of
// a row for messages, cell indices, flag words), each throwing InputError
// "file:line: column X: expected ..., found ...".
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "grid.hpp"
#include "header.hpp"
#include "table.hpp"

namespace vt {

// A table of grid cells read back, besides its rows.
struct GridTable {
    Header header;
    Grid grid;  // from the header's grid key: the grid the counts were made on
    std::string source;
};
// That of a table as read; InputError when the grid key is missing or bad.
GridTable grid_table_of(const Table& t);
// The cell (i, j) of row r, from columns 0 and 1, inside the grid.
std::pair<int, int> grid_cell(const Table& t, std::size_t r, const Grid& g);

// "(i,j)", the way messages name a cell.
std::string cell_name(int i, int j);
// "file:line" of row r.
std::string where_row(const Table& t, std::size_t r);
// Column c of row r as a cell index in 1..max.
int cell_index(const Table& t, std::size_t r, std::size_t c, long long max);
// Column c of row r as a flag: one non-empty word.
std::string flag_word(const Table& t, std::size_t r, std::size_t c);
// Refuses (InputError naming `sources` and the cell) a computed row whose
// numbers, those of columns[first], columns[first + 1], ..., hold an
// infinity: inputs whose finite numbers are too large, or too small, to
// compute with (SPEC §5: a table never holds an inf).
[[noreturn]] void refuse_infinity(const std::string& sources, int i, int j, const std::string& column);
template <class Numbers>
void require_no_infinity(const std::string& sources, int i, int j, const std::vector<std::string>& columns,
                         std::size_t first, const Numbers& numbers) {
    std::size_t c = first;
    for (double v : numbers) {
        if (std::isinf(v)) refuse_infinity(sources, i, j, columns[c]);
        ++c;
    }
}

// Column c of row r as a number that is nan or >= 0 (an error, a probability).
double nonnegative_or_nan(const Table& t, std::size_t r, std::size_t c);
// A row flagged "ok" has finite numbers in columns [first, last): the
// writers flag every value they could not compute.
void require_finite_if_ok(const Table& t, std::size_t r, const std::string& flag, std::size_t first,
                          std::size_t last);

}  // namespace vt
