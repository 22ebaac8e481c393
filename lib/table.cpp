#include "table.hpp"

#include <cstring>

#include "errors.hpp"
#include "io.hpp"

namespace vt {

std::size_t Table::column(const std::string& name) const {
    for (std::size_t c = 0; c < columns.size(); ++c)
        if (columns[c] == name) return c;
    throw InputError(source + ": " + kind + " table has no column '" + name + "'");
}

double Table::number(std::size_t row, std::size_t col) const {
    return parse_double(rows[row][col],
                        source + ":" + std::to_string(line_of(row)) + ": column " + columns[col]);
}

long long Table::integer(std::size_t row, std::size_t col) const {
    return parse_int(rows[row][col],
                     source + ":" + std::to_string(line_of(row)) + ": column " + columns[col]);
}

static std::vector<std::string> split_tabs(const std::string& line) {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (true) {
        std::size_t tab = line.find('\t', start);
        out.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
        if (tab == std::string::npos) break;
        start = tab + 1;
    }
    return out;
}

Table read_table(std::FILE* in, const std::string& name, const std::string& kind,
                 const std::vector<std::string>& required_columns) {
    Table t;
    t.kind = kind;
    t.source = name;
    LineReader lines(in, name);
    std::string line;
    const std::string magic = "vibrotemp-" + kind;
    if (!lines.next(line))
        throw InputError(name + ": empty input, expected a " + kind + " table ('# " + magic + " 1')");
    if (line.rfind("# vibrotemp-", 0) != 0)
        throw InputError(lines.where() + ": expected '# " + magic + " 1' as the first line, found '" +
                         truncate_for_message(line) + "'");
    {
        std::string rest = line.substr(2);
        std::size_t sp = rest.find(' ');
        std::string found_kind = rest.substr(0, sp);
        if (found_kind != magic)
            throw InputError(lines.where() + ": expected a " + kind + " table ('" + magic +
                             "'), found '" + found_kind + "'");
        std::string ver = sp == std::string::npos ? "" : rest.substr(sp + 1);
        long long major = parse_int(ver.substr(0, ver.find('.')), lines.where() + ": version");
        if (major != 1)
            throw InputError(lines.where() + ": unsupported " + kind + " table version " + ver +
                             " (this build reads version 1)");
        t.version = static_cast<int>(major);
    }
    bool have_columns = false;
    while (lines.next(line)) {
        if (line.empty()) continue;
        if (!have_columns && line[0] == '#') {
            std::string body = line.size() > 2 ? line.substr(2) : "";
            std::size_t sp = body.find(' ');
            if (line.size() < 2 || line[1] != ' ' || body.empty() || sp == 0)
                throw InputError(lines.where() + ": malformed header line '" +
                                 truncate_for_message(line) + "' (expected '# key value')");
            t.header.add(body.substr(0, sp), sp == std::string::npos ? "" : body.substr(sp + 1));
            continue;
        }
        if (!have_columns) {
            t.columns = split_tabs(line);
            if (t.columns.size() < required_columns.size() ||
                !std::equal(required_columns.begin(), required_columns.end(), t.columns.begin()))
                throw InputError(lines.where() + ": expected the " + kind + " columns '" +
                                 join(required_columns, " ") + "', found '" +
                                 truncate_for_message(join(t.columns, " ")) + "'");
            have_columns = true;
            continue;
        }
        if (line[0] == '#') {
            // Trailing summary lines (correct writes them) go to the header too.
            std::string body = line.substr(line.size() > 1 ? 2 : 1);
            std::size_t sp = body.find(' ');
            t.header.add(body.substr(0, sp), sp == std::string::npos ? "" : body.substr(sp + 1));
            continue;
        }
        auto cells = split_tabs(line);
        if (cells.size() != t.columns.size())
            throw InputError(lines.where() + ": expected " + std::to_string(t.columns.size()) +
                             " tab-separated fields, found " + std::to_string(cells.size()));
        t.row_lines.push_back(lines.line_number());
        t.rows.push_back(std::move(cells));
    }
    if (!have_columns) throw InputError(name + ": " + kind + " table has no column line (truncated?)");
    return t;
}

Table read_table_file(const std::string& path, const std::string& kind,
                      const std::vector<std::string>& required_columns) {
    InputFile f(path);
    return read_table(f.get(), f.name(), kind, required_columns);
}

TableWriter::TableWriter(std::FILE* out, const std::string& kind, int version, const Header& header,
                         const std::vector<std::string>& columns)
    : out_(out), ncol_(columns.size()) {
    std::fprintf(out_, "# vibrotemp-%s %d\n", kind.c_str(), version);
    for (const auto& [k, v] : header.entries()) std::fprintf(out_, "# %s %s\n", k.c_str(), v.c_str());
    std::fputs(join(columns, "\t").c_str(), out_);
    std::fputc('\n', out_);
}

void TableWriter::cell(const std::string& s) {
    if (in_row_) std::fputc('\t', out_);
    std::fputs(s.c_str(), out_);
    ++in_row_;
}
void TableWriter::cell(double v) { cell(format_double(v)); }
void TableWriter::cell(long long v) { cell(std::to_string(v)); }

void TableWriter::end_row() {
    if (in_row_ != ncol_)
        throw std::logic_error("TableWriter: row with " + std::to_string(in_row_) + " cells, expected " +
                               std::to_string(ncol_));
    std::fputc('\n', out_);
    in_row_ = 0;
}

}  // namespace vt
