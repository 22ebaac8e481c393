// Fuzz target: the teff table as correct reads it (read_teff_file,
// teff_rows), and the t0 table's reader, on the same bytes.
#include "correction.hpp"
#include "extrapolate.hpp"
#include "memfile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const fuzz::MemFile file(data, size);
    fuzz::refusal_allowed([&] { vt::teff_rows(vt::read_teff_file(file.path())); });
    fuzz::refusal_allowed([&] {
        const vt::Table t0 = vt::read_t0_file(file.path());
        t0.header.find("summary.T0_mean");
    });
    return 0;
}
