#include "cli.hpp"

#include <algorithm>
#include <boost/program_options/errors.hpp>
#include <cstdio>
#include <iostream>
#include <csignal>
#include <fcntl.h>
#include <sys/stat.h>
#include <new>
#include <unistd.h>

#include "errors.hpp"
#include "options.hpp"

namespace vt {

int run_tool(const char* tool, const std::function<int()>& body) {
    auto fail = [tool](const std::string& what, int code) {
        std::fflush(stdout);
        std::cerr << tool << ": error: " << what << "\n";
        return code;
    };
    // A reader that went away (dem | head) ends a tool at its next write, the
    // way Unix filters end: quietly, by SIGPIPE. A parent that ignores SIGPIPE
    // (some CI runners and language runtimes do) would pass that on and turn
    // it into a write error and a message instead.
    std::signal(SIGPIPE, SIG_DFL);
    try {
        int status = body();
        std::cout.flush();
        if (std::fflush(stdout) != 0 || !std::cout)
            return fail("writing standard output failed", 1);
        return status;
    } catch (const InputError& e) {
        return fail(e.what(), 2);
    } catch (boost::program_options::error& e) {
        return fail(option_error_text(e) + " (see --help)", 2);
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

std::string command_line(int argc, char** argv, const std::vector<std::string>& skip) {
    std::string out;
    for (int i = 0; i < argc; ++i) {
        const std::string a = argv[i];
        const auto hit = std::find_if(skip.begin(), skip.end(), [&](const std::string& name) {
            return a == "--" + name || a.rfind("--" + name + "=", 0) == 0;
        });
        if (hit != skip.end()) {
            if (a == "--" + *hit) ++i;  // its value is the next word
            continue;
        }
        if (!out.empty()) out += ' ';
        out += shell_quote(a);
    }
    return out;
}

bool stderr_is_tty() { return isatty(STDERR_FILENO) != 0; }

void prepare_stream_stdout() {
    std::setvbuf(stdout, nullptr, _IONBF, 0);
#ifdef F_SETPIPE_SZ
    struct stat st;
    // Best effort: above /proc/sys/fs/pipe-max-size the call fails and the
    // pipe keeps its size, which is only slower.
    if (fstat(STDOUT_FILENO, &st) == 0 && S_ISFIFO(st.st_mode)) (void)fcntl(STDOUT_FILENO, F_SETPIPE_SZ, 1 << 20);
#endif
}

}  // namespace vt
