// The machine's speed at this moment: a chain of dependent integer
// additions, one per loop iteration, timed. An addition waits for the one
// before, so the chain runs at one a cycle and the rate is about the clock
// of the core the process runs on. On a virtual machine whose clock, or
// share of the host, changes from minute to minute (docs/performance.md),
// it tells a slower engine from a slower machine: pipelines/bench.sh
// measures it on every CPU before and after its figures.
#include <boost/program_options.hpp>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

#include "cli.hpp"
#include "errors.hpp"
#include "options.hpp"

namespace po = boost::program_options;

namespace {

// Seconds for `n` dependent additions. The empty asm takes x in and out of
// a register, so the compiler can neither fold the additions into one nor
// drop them.
double chain_seconds(std::uint64_t n) {
    std::uint64_t x = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (std::uint64_t k = 0; k < n; ++k) {
        x += 1;
        asm volatile("" : "+r"(x));
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (x != n) throw vt::RuntimeFailure("the chain of additions miscounted");
    return secs;
}

}  // namespace

int main(int argc, char** argv) {
    return vt::run_tool("bench-clock", [&] {
        long long additions = 0;
        po::options_description opts(
            "Usage: bench-clock [--additions N]\n"
            "Dependent integer additions per second on the CPU this process runs on: about its clock rate\n"
            "now. One line on standard output: clock RATE additions/s.\n"
            "Example: taskset -c 1 bench-clock --additions 500000000\nOptions");
        opts.add_options()("help,h", "show this help and exit")(
            "additions", po::value(&additions)->default_value(1'000'000'000),
            "length of the chain (about 0.3 s at 3e9 a second)");
        po::variables_map vm;
        if (!vt::parse_options(argc, argv, opts, {}, {}, vm)) return 0;
        if (additions < 1000000)
            throw vt::InputError("--additions: expected at least 1000000, found " + std::to_string(additions));
        const double secs = chain_seconds(static_cast<std::uint64_t>(additions));
        std::printf("clock %.4g additions/s (%lld in %.3g s)\n", static_cast<double>(additions) / secs, additions,
                    secs);
        return 0;
    });
}
