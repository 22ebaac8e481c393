#pragma once
// Typed errors thrown by library code. Library code never calls exit();
// each tool catches once in main (see cli.hpp) and maps the type to the exit
// status: bad input or usage -> 2, a failure while running -> 1.
#include <stdexcept>
#include <string>

namespace vt {

// Bad input or usage: a malformed file, a missing key, a refused option value.
// Exit status 2.
struct InputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// A failure while running on valid input: the simulation blew up (NaN,
// overlap beyond the limit, a particle leaving the vessel), an I/O failure.
// Exit status 1.
struct RuntimeFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// "where: what" helper so messages name the file and line consistently.
inline std::string at(const std::string& where, const std::string& what) {
    return where + ": " + what;
}

}  // namespace vt
