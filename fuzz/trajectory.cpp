// Fuzz target: the trajectory reader (header, binary and text frames) and
// its two consumers, cellify's counting and bedstats, on any bytes.
#include "bedstats.hpp"
#include "counts.hpp"
#include "io.hpp"
#include "memfile.hpp"
#include "trajectory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const fuzz::MemFile file(data, size);
    for (const bool allow_truncated : {false, true}) {
        fuzz::refusal_allowed([&] {
            vt::InputFile in(file.path());
            vt::TrajectoryReader reader(in.get(), "fuzz.traj", allow_truncated);
            vt::CountOptions opt;
            opt.blocks = 3;
            vt::CountSummary summary;
            const vt::Counts counts = vt::count_trajectory(reader, "fuzz.traj", opt, summary);
            if (counts.cells.size() != static_cast<std::size_t>(counts.blocks) * counts.grid.cells()) std::abort();
        });
    }
    fuzz::refusal_allowed([&] {
        vt::InputFile in(file.path());
        vt::TrajectoryReader reader(in.get(), "fuzz.traj", true);
        vt::bed_stats(reader, 11, 11, 4);
    });
    return 0;
}
