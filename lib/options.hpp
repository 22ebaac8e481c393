#pragma once
// The command-line parsing every tool shares: visible options (what --help
// shows), hidden ones (if any), the positional arguments going to one
// option, and --help honoured before anything is checked.
#include <boost/program_options.hpp>

namespace vt {

// The hidden option the positional arguments go to, and how many it takes
// (-1: all of them); {} for a program that takes none.
struct Positional {
    const char* name = nullptr;
    int max_count = 0;
};

// Parses argv into vm. With --help: prints `visible`, then `help_note` (if
// any), on standard output and returns false, before the options are
// validated (po::notify), so --help works whatever else is missing or wrong.
// Otherwise validates and returns true. Malformed options throw Boost's
// errors (run_tool: exit 2).
bool parse_options(int argc, char** argv, const boost::program_options::options_description& visible,
                   const boost::program_options::options_description& hidden, Positional positional,
                   boost::program_options::variables_map& vm, const char* help_note = "");

// Boost's message for `e`, the text its what() would give, but safe from a
// value that holds one of its placeholders (an argument '--x%option%', a
// scene line 'n%invalid_line%'), on which what() never returns. Alters the
// values `e` keeps for its message: call it on an error about to be dropped.
std::string option_error_text(boost::program_options::error& e);

}  // namespace vt
