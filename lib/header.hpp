#pragma once
// An ordered list of "key value" pairs: the header of every stream and table.
// Keys may repeat (force_cell, command); order is kept so that provenance
// reads top-down from the first tool to the last.
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace vt {

class Header {
public:
    using Entry = std::pair<std::string, std::string>;

    void add(std::string key, std::string value);
    void add(std::string key, double value);  // printed so it reads back exactly
    // Appends every entry of `other`, in order.
    void append(const Header& other);
    // Replaces the first entry with this key, or appends.
    void set(std::string key, std::string value);

    bool has(const std::string& key) const;
    std::optional<std::string> find(const std::string& key) const;
    // Required values; `where` names the source in the error message.
    const std::string& get(const std::string& key, const std::string& where) const;
    double get_double(const std::string& key, const std::string& where) const;
    long long get_int(const std::string& key, const std::string& where) const;
    std::vector<std::string> all(const std::string& key) const;

    // Records which tool made this output: "program NAME VERSION" and
    // "command ARGV". Earlier tools' lines, carried over, stay above.
    void add_provenance(const std::string& tool, const std::string& command_line);

    const std::vector<Entry>& entries() const { return entries_; }

private:
    std::vector<Entry> entries_;
};

// Number formatting shared by every writer: shortest text that reads back to
// the same double ("%.17g" trimmed), "nan" for NaN.
std::string format_double(double v);
// Strict parsers: the whole string must be a number; throw InputError naming `where`.
double parse_double(const std::string& s, const std::string& where);
long long parse_int(const std::string& s, const std::string& where);
// parse_int for an int (a cell index): out of range is refused, never narrowed
// (a truncated 2^32 + 3 would be 3).
int parse_int32(const std::string& s, const std::string& where);

}  // namespace vt
