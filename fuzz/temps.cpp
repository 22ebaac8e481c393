// Fuzz target: the temps table reader and extrap's fit of what it accepts
// (extrapolate_files, as the tool calls it): the result never holds an
// infinity (SPEC §5: a number, or nan with a flag; absurd inputs refused).
#include <cmath>

#include "extrapolate.hpp"
#include "memfile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const fuzz::MemFile file(data, size);
    fuzz::refusal_allowed([&] {
        for (const auto& row : vt::extrapolate_files({file.path()}, vt::ExtrapOptions{}).rows)
            for (double v : row.numbers())
                if (std::isinf(v)) std::abort();
    });
    return 0;
}
