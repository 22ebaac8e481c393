#pragma once
// The flow table (SPEC section 5; docs/formats/flow.md): written by einstein
// from baseline counts, read by probe (cell -> e_perp and flag) and correct
// (cell -> J, its errors, e_perp, flag). Its columns, record, writer and
// reader; the one definition of the format.
#include <array>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "header.hpp"
#include "table_rows.hpp"

namespace vt {

// One row. Flags: ok, empty, too_few_blocks, flow_unresolved.
struct FlowRecord {
    static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    int i = 0, j = 0;
    long long occupancy = 0;
    double Jx = nan, Jx_err = nan, Jy = nan, Jy_err = nan, Pxout = nan, Pyout = nan;
    double ex = nan, ey = nan, Pperp = nan, Pperp_err = nan;
    std::string flag;
    // The numbers of the columns Jx .. Pperp_err, in the table's order.
    std::array<double, 10> numbers() const {
        return {Jx, Jx_err, Jy, Jy_err, Pxout, Pyout, ex, ey, Pperp, Pperp_err};
    }
};

const std::vector<std::string>& flow_table_columns();
void write_flow_table(std::FILE* out, const Header& header, const std::vector<FlowRecord>& rows);

// A flow table read back (or built in memory: set header, grid and source,
// then add() the rows).
struct FlowTable : GridTable {
    FlowTable() = default;
    explicit FlowTable(GridTable head) : GridTable(std::move(head)) {}

    std::vector<FlowRecord> cells;  // in file order; append with add() only

    // Appends a row; InputError naming `where` for a cell outside the grid or
    // given twice.
    void add(const FlowRecord& row, const std::string& where);
    // The row of cell (i, j), or nullptr when the table has none.
    const FlowRecord* find(int i, int j) const;

private:
    std::vector<int> position_;  // grid.index -> position in cells, -1 if absent
};

// Reads and validates a flow table ("-" = standard input): the columns, the
// grid key, cells inside the grid and each at most once, numbers, one-word
// flags.
FlowTable read_flow_table(const std::string& path);

}  // namespace vt
