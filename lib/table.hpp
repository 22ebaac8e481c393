#pragma once
// The tab-separated tables (counts, flow, temps, teff, t0): one "# key value"
// line per header entry, the first being "# vibrotemp-KIND VERSION", then one
// line of column names, then one row per line. See docs/formats.md.
#include <cstdio>
#include <string>
#include <vector>

#include "header.hpp"

namespace vt {

struct Table {
    std::string kind;      // "counts", "flow", "temps", "teff", "t0"
    int version = 1;       // major version
    Header header;         // everything between the magic line and the columns
    std::vector<std::string> columns;
    std::vector<std::vector<std::string>> rows;
    std::string source;    // file name, for messages

    // Index of a column; throws InputError naming the file if absent.
    std::size_t column(const std::string& name) const;
    // Cell value as a number (nan allowed, inf refused) / integer / string,
    // with "file:line: column X" in the message on failure.
    double number(std::size_t row, std::size_t col) const;
    long long integer(std::size_t row, std::size_t col) const;
    // Line number in the source file of a row, for messages.
    long line_of(std::size_t row) const { return row_lines[row]; }
    std::vector<long> row_lines;
};

// Reads a table; refuses another kind, another major version, a missing
// column line, missing `required_columns` (in this order, as a prefix or
// exactly: the SPEC fixes them), or rows of the wrong width. `name` is the
// file name used in messages ("-" means standard input).
Table read_table(std::FILE* in, const std::string& name, const std::string& kind,
                 const std::vector<std::string>& required_columns);
Table read_table_file(const std::string& path, const std::string& kind,
                      const std::vector<std::string>& required_columns);

// Writes the table to `out` (header lines, column line, rows).
class TableWriter {
public:
    TableWriter(std::FILE* out, const std::string& kind, int version, const Header& header,
                const std::vector<std::string>& columns);
    // One row; values are written in order, numbers via format_double.
    void cell(double v);
    void cell(long long v);
    void cell(const std::string& s);
    void end_row();

private:
    std::FILE* out_;
    std::size_t ncol_, in_row_ = 0;
};

}  // namespace vt
