#include "header.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "errors.hpp"
#include "io.hpp"
#include "version.hpp"

namespace vt {

void Header::add(std::string key, std::string value) {
    entries_.emplace_back(std::move(key), std::move(value));
}

void Header::add(std::string key, double value) { add(std::move(key), format_double(value)); }

void Header::append(const Header& other) {
    entries_.insert(entries_.end(), other.entries_.begin(), other.entries_.end());
}

void Header::set(std::string key, std::string value) {
    for (auto& e : entries_)
        if (e.first == key) {
            e.second = std::move(value);
            return;
        }
    add(std::move(key), std::move(value));
}

bool Header::has(const std::string& key) const { return find(key).has_value(); }

std::optional<std::string> Header::find(const std::string& key) const {
    for (const auto& e : entries_)
        if (e.first == key) return e.second;
    return std::nullopt;
}

const std::string& Header::get(const std::string& key, const std::string& where) const {
    for (const auto& e : entries_)
        if (e.first == key) return e.second;
    throw InputError(at(where, "header has no '" + key + "' line"));
}

double Header::get_double(const std::string& key, const std::string& where) const {
    return parse_double(get(key, where), where + ": header key '" + key + "'");
}

long long Header::get_int(const std::string& key, const std::string& where) const {
    return parse_int(get(key, where), where + ": header key '" + key + "'");
}

std::vector<std::string> Header::all(const std::string& key) const {
    std::vector<std::string> out;
    for (const auto& e : entries_)
        if (e.first == key) out.push_back(e.second);
    return out;
}

void Header::add_provenance(const std::string& tool, const std::string& command_line) {
    add("program", tool + " " + version);
    add("command", command_line);
}

std::string format_double(double v) {
    if (std::isnan(v)) return "nan";
    char buf[32];
    for (int prec = 6; prec <= 17; ++prec) {
        std::snprintf(buf, sizeof buf, "%.*g", prec, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

double parse_double(const std::string& s, const std::string& where) {
    const char* begin = s.c_str();
    char* end = nullptr;
    errno = 0;
    double v = std::strtod(begin, &end);
    if (s.empty() || end == begin || *end != '\0')
        throw InputError(where + ": expected a number, found '" + truncate_for_message(s) + "'");
    if (errno == ERANGE && std::isinf(v))
        throw InputError(where + ": number out of range: '" + truncate_for_message(s) + "'");
    if (std::isinf(v)) throw InputError(where + ": infinite value '" + truncate_for_message(s) + "'");
    return v;
}

long long parse_int(const std::string& s, const std::string& where) {
    const char* begin = s.c_str();
    char* end = nullptr;
    errno = 0;
    long long v = std::strtoll(begin, &end, 10);
    if (s.empty() || end == begin || *end != '\0')
        throw InputError(where + ": expected an integer, found '" + truncate_for_message(s) + "'");
    if (errno == ERANGE) throw InputError(where + ": integer out of range: '" + truncate_for_message(s) + "'");
    return v;
}

int parse_int32(const std::string& s, const std::string& where) {
    const long long v = parse_int(s, where);
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
        throw InputError(where + ": integer out of range: '" + truncate_for_message(s) + "'");
    return static_cast<int>(v);
}

}  // namespace vt
