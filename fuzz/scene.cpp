// Fuzz target: the scene parser, the echo of what it accepts into a stream
// header, and the engine's set-up of that scene (its lattice, no steps). The
// set-up may also fail as dem does at step 0, with a RuntimeFailure (exit 1:
// e.g. a lattice of disks rising above the escape height).
#include "dem/engine.hpp"
#include "memfile.hpp"
#include "scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const fuzz::MemFile file(data, size);
    fuzz::refusal_allowed([&] {
        const vt::Scene scene = vt::load_scene(file.path());
        scene.echo();
        try {
            vt::Engine engine(scene);
        } catch (const vt::RuntimeFailure&) {
        }
    });
    return 0;
}
