// Checkpoints (docs/formats/checkpoint.md):
// 1. the file reads back exactly what was written (doubles bit for bit), and
//    keeps the previous generation as .prev;
// 2. every truncation and every changed byte of a checkpoint is refused,
//    naming the file, as is a checkpoint of another tool;
// 3. the periodic frames are the first at or after each multiple of T;
// 4. the stream fingerprint ignores the last command line only;
// 5. an engine restored from a checkpoint continues bit for bit like the one
//    that was saved (friction, several species, external forces), and so
//    does a cell counter; the command line leaves out run control.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "checkpoint.hpp"
#include "cli.hpp"
#include "counts.hpp"
#include "dem/engine.hpp"
#include "errors.hpp"
#include "rng.hpp"
#include "support/dem_scene.hpp"
#include "support/same_state.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

// A temporary directory, removed with everything in it.
struct TempDir {
    std::filesystem::path path;
    TempDir() {
        std::string pattern = (std::filesystem::temp_directory_path() / "vt-checkpoint-XXXXXX").string();
        REQUIRE(mkdtemp(pattern.data()));
        path = pattern;
    }
    ~TempDir() { std::filesystem::remove_all(path); }
    std::string file(const std::string& name) const { return (path / name).string(); }
};

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

const std::vector<double> awkward = {1.0 / 3, -0.0, std::numeric_limits<double>::denorm_min(),
                                     std::numeric_limits<double>::max(), -1e-300, 6.2};

void write_sample(const std::string& path, const std::string& tool = "dem") {
    vt::CheckpointWriter w(tool);
    w.add("fingerprint", "0123456789abcdef");
    w.add_int("stream_frames", 42);
    w.add_double("t", 1.0 / 3);
    w.array("doubles", awkward);
    w.array("i32", std::vector<std::int32_t>{-5, 0, 7});
    w.array("u32", std::vector<std::uint32_t>{1, 4000000000u});
    w.array("u64", std::vector<std::uint64_t>{0, std::uint64_t{1} << 53});
    w.array("empty", std::vector<double>{});
    vt::Header h;
    h.add("format", "binary");
    h.add("command", "dem 'a b' scene.ini");
    w.header("stream_header", h);
    w.commit(path);
}

using vt_test::same_bits;

}  // namespace

TEST_CASE("checkpoint: reads back exactly what was written, keeps the previous one", "[checkpoint]") {
    TempDir dir;
    const std::string path = dir.file("c");
    write_sample(path);
    const vt::CheckpointReader r(path, "dem");
    CHECK(r.get("fingerprint") == "0123456789abcdef");
    CHECK(r.get_int("stream_frames") == 42);
    CHECK(r.get_double("t") == 1.0 / 3);
    std::vector<double> d;
    r.array("doubles", d, awkward.size());
    CHECK(same_bits(d, awkward));
    std::vector<std::int32_t> i;
    r.array("i32", i);
    CHECK(i == std::vector<std::int32_t>{-5, 0, 7});
    std::vector<std::uint32_t> u;
    r.array("u32", u);
    CHECK(u == std::vector<std::uint32_t>{1, 4000000000u});
    std::vector<std::uint64_t> l;
    r.array("u64", l);
    CHECK(l == std::vector<std::uint64_t>{0, std::uint64_t{1} << 53});
    r.array("empty", d, 0);
    CHECK(d.empty());
    const vt::Header h = r.header("stream_header");
    REQUIRE(h.entries().size() == 2);
    CHECK(h.entries()[1].second == "dem 'a b' scene.ini");
    CHECK_THROWS_WITH(r.array("doubles", d, 5), Contains(path) && Contains("has 6 values, expected 5"));
    CHECK_THROWS_WITH(r.array("i32", d), Contains("array i32 is i32, expected f64"));
    CHECK_THROWS_WITH(r.array("missing", d), Contains(path + ": no array missing"));

    const std::string first = slurp(path);
    vt::CheckpointWriter again("dem");
    again.add_int("stream_frames", 43);
    again.commit(path);
    CHECK(slurp(path + ".prev") == first);
    CHECK(vt::CheckpointReader(path, "dem").get_int("stream_frames") == 43);
    CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST_CASE("checkpoint: every truncation and every changed byte is refused, naming the file", "[checkpoint]") {
    TempDir dir;
    const std::string path = dir.file("c"), bad = dir.file("bad");
    write_sample(path);
    const std::string bytes = slurp(path);
    for (std::size_t n = 0; n < bytes.size(); ++n) {
        INFO("cut to " << n << " bytes");
        spit(bad, bytes.substr(0, n));
        CHECK_THROWS_AS(vt::CheckpointReader(bad, "dem"), vt::InputError);
        CHECK_THROWS_WITH(vt::CheckpointReader(bad, "dem"), StartsWith(bad + ": "));
    }
    for (std::size_t k = 0; k < bytes.size(); ++k) {
        INFO("byte " << k << " changed");
        std::string changed = bytes;
        changed[k] = static_cast<char>(changed[k] ^ 0x20);
        spit(bad, changed);
        CHECK_THROWS_WITH(vt::CheckpointReader(bad, "dem"), StartsWith(bad + ": "));
    }
    CHECK_THROWS_WITH(vt::CheckpointReader(path, "cellify"), Contains(path + ": a checkpoint of dem, not of cellify"));
}

TEST_CASE("checkpoint: periodic frames are the first at or after each multiple", "[checkpoint]") {
    // Exact binary fractions, so that the multiples are known exactly.
    auto due = [](double every, double dt, long long frames) {
        const vt::CheckpointSchedule s(every, dt);
        std::vector<long long> out;
        for (long long f = 0; f < frames; ++f)
            if (s.due(f)) out.push_back(f);
        return out;
    };
    // 0.625 k / 0.25: 2.5, 5, 7.5, 10, 12.5 -> frames 3, 5, 8, 10, 13.
    CHECK(due(0.625, 0.25, 14) == std::vector<long long>{3, 5, 8, 10, 13});
    // A multiple that falls on a frame is that frame.
    CHECK(due(0.5, 0.25, 9) == std::vector<long long>{2, 4, 6, 8});
    // Shorter than a frame: every frame but the first.
    CHECK(due(0.125, 0.25, 4) == std::vector<long long>{1, 2, 3});
    CHECK(due(0, 0.25, 4).empty());
    // The paper scene's sample_dt and the Makefile's default: one in 6145.
    const double sdt = 0.001627200416089516;
    const vt::CheckpointSchedule s(10000, sdt);
    for (long long k = 1; k <= 50; ++k) {
        const long long f = static_cast<long long>(std::ceil(static_cast<double>(k) * 10000 / sdt));
        INFO("multiple " << k << ", frame " << f);
        CHECK(s.due(f));
        CHECK_FALSE(s.due(f - 1));
        CHECK_FALSE(s.due(f + 1));
    }
    CHECK(vt::first_frame_at(0, 0.25) == 0);
    CHECK(vt::first_frame_at(0.5, 0.25) == 2);
    CHECK(vt::first_frame_at(0.6, 0.25) == 3);
}

TEST_CASE("checkpoint: the stream fingerprint ignores the last command line only", "[checkpoint]") {
    vt::Header a;
    a.add("format", "binary");
    a.add("seed", "3");
    a.add("command", "dem --seed 3 scene.ini");
    vt::Header b = a;
    b.set("command", "dem scene.ini --seed 3 --resume x");
    CHECK(vt::stream_fingerprint(a) == vt::stream_fingerprint(b));
    CHECK(vt::stream_difference(a, b).empty());
    vt::Header c = a;
    c.set("seed", "4");
    CHECK(vt::stream_fingerprint(a) != vt::stream_fingerprint(c));
    CHECK(vt::stream_difference(a, c) == "'seed 3' where this run has 'seed 4'");
    vt::Header d = a;
    d.add("force_cell", "5 5 0 1 0.5");
    CHECK(vt::stream_difference(d, a) == "'force_cell 5 5 0 1 0.5' where this run has nothing");
}

TEST_CASE("checkpoint: a restored engine continues bit for bit", "[checkpoint]") {
    TempDir dir;
    for (const vt_test::LoopVariant& c : vt_test::step_loop_variants()) {
        INFO(c.name);
        vt::Engine a(c.scene, c.forced);
        a.run(30000);  // long past the settling: other disks at the walls than at the start
        const std::string path = dir.file(c.name);
        vt::CheckpointWriter w("dem");
        a.save(w);
        w.commit(path);
        vt::Engine b(c.scene, c.forced);
        b.restore(vt::CheckpointReader(path, "dem"));
        // The list is rebuilt at the same steps: what decides a rebuild
        // (the reference positions, the skins, the list's frame) was
        // restored too, though the trajectory would not show it.
        int apart = 0;
        for (int step = 0; step < 400; ++step) {
            a.run(1);
            b.run(1);
            apart += a.stats().rebuilds != b.stats().rebuilds;
        }
        CHECK(apart == 0);
        a.run(1601);
        b.run(1601);
        vt_test::check_same_state(a, b);
    }
}

TEST_CASE("checkpoint: a restored engine counts its list builds on, after set_skin()", "[checkpoint]") {
    // After set_skin() (a list configured afresh) the restored engine goes
    // on counting from the checkpoint's builds.
    TempDir dir;
    const vt::Scene scene = vt_test::paper_scene("uniform", {"friction.mu=0.5"});
    vt::Engine a(scene);
    a.run(4000);
    a.set_skin(0.1, 0);
    a.run(1000);
    const std::string path = dir.file("skin");
    vt::CheckpointWriter w("dem");
    a.save(w);
    w.commit(path);
    vt::Engine b(scene);
    b.set_skin(0.1, 0);  // the list's settings are the engine's, not the checkpoint's
    b.restore(vt::CheckpointReader(path, "dem"));
    CHECK(b.stats().rebuilds == a.stats().rebuilds);
    a.run(2001);
    b.run(2001);
    vt_test::check_same_state(a, b);
}

TEST_CASE("checkpoint: an engine of another scene refuses the checkpoint", "[checkpoint]") {
    TempDir dir;
    const std::string path = dir.file("c");
    vt::Engine a(vt_test::paper_scene("uniform"));
    vt::CheckpointWriter w("dem");
    a.save(w);
    w.commit(path);
    vt::Engine fewer(vt_test::paper_scene("uniform", {"particles.count=60"}));
    CHECK_THROWS_WITH(fewer.restore(vt::CheckpointReader(path, "dem")), Contains(path) && Contains("expected 60"));
}

TEST_CASE("checkpoint: an engine refuses a checkpoint without the list's frame, or with a non-finite one",
          "[checkpoint]") {
    // The checkpoint of a build from before the frame (no frame_vy line),
    // and one whose frame is nan, with their checksums made right again
    // (FNV-1a 64 of every byte before the checksum line, the format's
    // spec): refused, naming the file and what is wrong.
    TempDir dir;
    const vt::Scene scene = vt_test::paper_scene("uniform");
    const std::string path = dir.file("c");
    vt::Engine a(scene);
    a.run(100);
    vt::CheckpointWriter w("dem");
    a.save(w);
    w.commit(path);
    const std::string bytes = slurp(path);
    const std::size_t at = bytes.find("\nframe_vy ") + 1, end = bytes.find('\n', at) + 1;
    REQUIRE(at > 0);
    auto rewritten = [&](const std::string& line) {  // the frame_vy line replaced by `line`
        const std::string body = bytes.substr(0, at) + line + bytes.substr(end, bytes.size() - 26 - end);
        std::uint64_t h = 0xcbf29ce484222325ull;
        for (const char c : body) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
        char sum[17];
        std::snprintf(sum, sizeof sum, "%016llx", static_cast<unsigned long long>(h));
        const std::string out = dir.file("rewritten-" + std::to_string(line.size()));
        spit(out, body + "checksum " + sum + "\n");
        return out;
    };
    vt::Engine b(scene);
    // The rewriting itself keeps a checkpoint whole: the same line back is read.
    REQUIRE_NOTHROW(b.restore(vt::CheckpointReader(rewritten(bytes.substr(at, end - at)), "dem")));
    const std::string old = rewritten("");
    CHECK_THROWS_WITH(b.restore(vt::CheckpointReader(old, "dem")), Contains(old) && Contains("no 'frame_vy' line"));
    const std::string nan = rewritten("frame_vy nan\n");
    CHECK_THROWS_WITH(b.restore(vt::CheckpointReader(nan, "dem")), Contains(nan) && Contains("frame") &&
                                                                       Contains("not finite"));
}

TEST_CASE("checkpoint: a restored cell counter counts on as if never stopped", "[checkpoint]") {
    vt::Grid g;
    g.ell = 1;
    g.nx = 4;
    g.ny = 3;
    // Random walkers over and out of the grid, two fields per particle.
    const std::size_t particles = 30;
    vt::Rng rng(11);
    std::vector<vt::Frame> frames(60);
    std::vector<double> x(particles), y(particles);
    for (std::size_t k = 0; k < particles; ++k) x[k] = 4 * rng.uniform(), y[k] = 3 * rng.uniform();
    for (vt::Frame& f : frames) {
        f.y_bottom = 0;
        for (std::size_t k = 0; k < particles; ++k) {
            x[k] += 0.6 * (rng.uniform() - 0.5);
            y[k] += 0.6 * (rng.uniform() - 0.5);
            f.data.push_back(static_cast<float>(x[k]));
            f.data.push_back(static_cast<float>(y[k]));
        }
    }
    TempDir dir;
    for (std::size_t stop : {1, 2, 8, 9, 30, 59}) {
        INFO("stopped after " << stop << " frames");
        vt::CellCounter first(g, 7, 2, particles - 2, 2);
        for (std::size_t f = 0; f < stop; ++f) first.add(frames[f]);
        const std::string path = dir.file("k" + std::to_string(stop));
        vt::CheckpointWriter w("cellify");
        first.save(w);
        w.commit(path);
        vt::CellCounter rest(g, 7, 2, particles - 2, 2);
        rest.restore(vt::CheckpointReader(path, "cellify"));
        for (std::size_t f = stop; f < frames.size(); ++f) rest.add(frames[f]);
        vt::CellCounter whole(g, 7, 2, particles - 2, 2);
        for (const vt::Frame& f : frames) whole.add(f);
        CHECK(rest.frames() == whole.frames());
        CHECK(rest.blocks() == whole.blocks());
        CHECK(rest.moves() == whole.moves());
        CHECK(rest.skipped() == whole.skipped());
        const std::vector<vt::CellCounts> a = whole.finish(), b = rest.finish();
        REQUIRE(a.size() == b.size());
        for (std::size_t k = 0; k < a.size(); ++k) {
            INFO("entry " << k);
            CHECK(std::memcmp(&a[k], &b[k], sizeof a[k]) == 0);
        }
    }
}

TEST_CASE("checkpoint: the recorded command line leaves out run control", "[checkpoint]") {
    std::vector<std::string> args = {"dem",          "--checkpoint", "c.dem", "--seed", "3", "--checkpoint-every=50",
                                     "--resume",     "c.dem",        "--stop-after", "1", "scene.ini"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    CHECK(vt::command_line(static_cast<int>(argv.size()), argv.data(), vt::run_control_options()) ==
          "dem --seed 3 scene.ini");
    CHECK(vt::command_line(static_cast<int>(argv.size()), argv.data()) ==
          "dem --checkpoint c.dem --seed 3 --checkpoint-every=50 --resume c.dem --stop-after 1 scene.ini");
}
