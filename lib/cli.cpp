#include "cli.hpp"

#include <boost/program_options/errors.hpp>
#include <cstdio>
#include <iostream>
#include <new>
#include <unistd.h>

#include "errors.hpp"

namespace vt {

int run_tool(const char* tool, const std::function<int()>& body) {
    auto fail = [tool](const std::string& what, int code) {
        std::fflush(stdout);
        std::cerr << tool << ": error: " << what << "\n";
        return code;
    };
    try {
        int status = body();
        std::cout.flush();
        if (std::fflush(stdout) != 0 || !std::cout)
            return fail("writing standard output failed", 1);
        return status;
    } catch (const InputError& e) {
        return fail(e.what(), 2);
    } catch (const boost::program_options::error& e) {
        return fail(std::string(e.what()) + " (see --help)", 2);
    } catch (const RuntimeFailure& e) {
        return fail(e.what(), 1);
    } catch (const std::bad_alloc&) {
        return fail("out of memory", 1);
    } catch (const std::exception& e) {
        return fail(e.what(), 1);
    }
}

static std::string shell_quote(const std::string& s) {
    if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                          "0123456789_-+=./,:@%") == std::string::npos)
        return s;
    std::string out = "'";
    for (char c : s) {
        if (c == '\'') out += "'\\''";
        else if (c == '\n' || c == '\t') out += ' ';  // headers are one line per key
        else out += c;
    }
    return out + "'";
}

std::string command_line(int argc, char** argv) {
    std::string out;
    for (int i = 0; i < argc; ++i) {
        if (i) out += ' ';
        out += shell_quote(argv[i]);
    }
    return out;
}

bool stderr_is_tty() { return isatty(STDERR_FILENO) != 0; }

}  // namespace vt
