#pragma once
// The temps table (SPEC section 5; docs/formats/temps.md): written by
// einstein --base from baseline and probe counts, read by extrap. Its
// columns, record, writer and reader; the one definition of the format.
#include <array>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "header.hpp"
#include "table_rows.hpp"

namespace vt {

// One row: the temperature T +- T_err of cell (i, j) measured with the force
// f = f_over_mg m g. Flags: ok, empty, too_few_blocks, drift_unresolved,
// drift_negative.
struct TempsRecord {
    static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    int i = 0, j = 0;
    double f_over_mg = nan, f = nan, Jperp = nan, Jperp_err = nan, Pperp = nan, T = nan, T_err = nan;
    std::string flag;
    // The numbers of the columns f_over_mg .. T_err, in the table's order.
    std::array<double, 7> numbers() const { return {f_over_mg, f, Jperp, Jperp_err, Pperp, T, T_err}; }
};

const std::vector<std::string>& temps_table_columns();
void write_temps_table(std::FILE* out, const Header& header, const std::vector<TempsRecord>& rows);

struct TempsTable : GridTable {
    std::vector<TempsRecord> rows;  // in file order; a cell may have several (forces, directions)
};

// Reads and validates a temps table ("-" = standard input): the columns, the
// grid key, cells inside the grid, numbers, a finite f, one-word flags.
TempsTable read_temps_table(const std::string& path);

}  // namespace vt
