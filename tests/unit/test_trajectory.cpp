// The trajectory stream (SPEC §5): binary and text carry the same numbers,
// dem's driver writes the same values in both formats, and the reader
// rejects bad magic, an unknown major version, a malformed header line, a
// missing required key and a truncated body, naming the problem (the
// truncated body is accepted with allow_truncated, keeping the complete
// frames).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "dem/simulate.hpp"
#include "errors.hpp"
#include "scene.hpp"
#include "support/dem_scene.hpp"
#include "trajectory.hpp"

using Catch::Matchers::Contains;

namespace {

using File = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

File temp_stream() {
    File f(std::tmpfile(), &std::fclose);
    REQUIRE(f);
    return f;
}

File stream_of(const std::string& bytes) {
    File f = temp_stream();
    REQUIRE(std::fwrite(bytes.data(), 1, bytes.size(), f.get()) == bytes.size());
    std::rewind(f.get());
    return f;
}

std::string contents(std::FILE* f) {
    std::fflush(f);
    std::rewind(f);
    std::string s;
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) s.append(buf, n);
    return s;
}

// Three particles of two species, with velocities; values chosen to stress
// the text format's f32 round trip (thirds, a subnormal, signed zero, the
// largest float, negative values).
constexpr long long particles = 3;
constexpr int fields = 4;
const std::vector<std::vector<float>> frames_data = {
    {1.f / 3, 2.f / 3, -0.f, 1e-3f, 5.5f, 0.1f, std::numeric_limits<float>::denorm_min(), -7.25f, 10.f / 7, 1e-30f,
     std::numeric_limits<float>::max(), -1.f / 9},
    {0.5f, 0.25f, 0.125f, -1.f, 2.f, 3.f, 4.f, 5.f, 6.f, 7.f, 8.f, 9.f},
    {9.f, 8.f, 7.f, 6.f, 5.f, 4.f, 3.f, 2.f, 1.f, 0.f, -1.f, -2.f},
};
const double times[] = {0, 0.1 / 3, 2.0 / 3};
const double bottoms[] = {0, 4.11 * std::sin(6.2 * 0.1 / 3), -1.0 / 7};

vt::Header test_header(bool binary) {
    std::vector<vt::SpeciesInfo> species = {{"soft", 2, 0.5, 1}, {"hard", 1, 0.75, 2.25}};
    vt::Header h = vt::TrajectoryMeta::stream_keys(binary, particles, species, 1, 98, 0.1 / 3, 3, true);
    h.add("width", 11.0);
    h.add("scene.cells.nx", "11");
    h.add("seed", "1");
    h.add_provenance("test", "test_trajectory");
    return h;
}

// A complete stream in either format.
std::string make_stream(bool binary) {
    File f = temp_stream();
    vt::TrajectoryWriter w(f.get(), test_header(binary), binary, particles, fields);
    for (int k = 0; k < 3; ++k) w.write(times[k], bottoms[k], frames_data[k].data());
    CHECK(w.frames_written() == 3);
    w.flush();
    return contents(f.get());
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string input_error(const std::string& bytes, bool allow_truncated = false) {
    File f = stream_of(bytes);
    return vt_test::error_message<vt::InputError>([&] {
        vt::TrajectoryReader r(f.get(), "mem.traj", allow_truncated);
        vt::Frame frame;
        while (r.next(frame)) {
        }
    });
}

// Replaces the first occurrence of `from` in the header part.
std::string edited(std::string s, const std::string& from, const std::string& to) {
    const std::size_t at = s.find(from);
    REQUIRE(at != std::string::npos);
    REQUIRE(at < s.find("end_header"));
    return s.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("trajectory: binary and text read back to the same values", "[dem][trajectory]") {
    for (bool binary : {true, false}) {
        INFO((binary ? "binary" : "text"));
        File f = stream_of(make_stream(binary));
        vt::TrajectoryReader r(f.get(), "mem.traj");
        const vt::TrajectoryMeta& m = r.meta();
        CHECK(m.binary == binary);
        CHECK(m.particles == particles);
        CHECK(m.frames == 3);
        CHECK(m.sample_dt == 0.1 / 3);
        CHECK(m.velocities);
        CHECK(m.fields() == 4);
        REQUIRE(m.species.size() == 2);
        CHECK(m.species[1].name == "hard");
        CHECK(m.species[1].radius == 0.75);
        CHECK(m.species[1].mass == 2.25);
        CHECK(m.header.find("scene.cells.nx").value_or("") == "11");
        CHECK(m.header.all("command").size() == 1);
        vt::Frame frame;
        for (int k = 0; k < 3; ++k) {
            REQUIRE(r.next(frame));
            CHECK(frame.t == times[k]);
            CHECK(frame.y_bottom == bottoms[k]);
            REQUIRE(frame.data.size() == frames_data[k].size());
            for (std::size_t v = 0; v < frame.data.size(); ++v) {
                INFO("frame " << k << " value " << v);
                CHECK(same_bits(frame.data[v], frames_data[k][v]));
            }
        }
        CHECK_FALSE(r.next(frame));
        CHECK_FALSE(r.truncated());
        CHECK(r.frames_read() == 3);
    }
}

TEST_CASE("trajectory: dem writes the same numbers in binary and in text", "[dem][trajectory]") {
    const vt::Scene scene = vt_test::paper_scene("uniform", {"run.equilibrate=0.5", "run.duration=0.4"});
    std::vector<vt::Frame> frames[2];
    vt::Header headers[2];
    for (int text = 0; text < 2; ++text) {
        vt::SimulationRequest req;
        req.scene_path = vt_test::source_dir() + "/pipelines/scenes/uniform.ini";
        req.text = text;
        req.velocities = true;
        File f = temp_stream();
        vt::simulate(scene, {}, req, f.get(), "dem", "dem test");
        std::rewind(f.get());
        vt::TrajectoryReader r(f.get(), text ? "text" : "binary");
        headers[text] = r.meta().header;
        for (vt::Frame frame; r.next(frame);) frames[text].push_back(frame);
        // ceil(duration / sample_dt) + 1 frames.
        CHECK(static_cast<long long>(frames[text].size()) ==
              static_cast<long long>(std::ceil(0.4 / (scene.dt * scene.sample_every) - 1e-9)) + 1);
    }
    REQUIRE(frames[0].size() == frames[1].size());
    for (std::size_t k = 0; k < frames[0].size(); ++k) {
        CHECK(frames[0][k].t == frames[1][k].t);
        CHECK(frames[0][k].y_bottom == frames[1][k].y_bottom);
        REQUIRE(frames[0][k].data.size() == 400);
        bool same = true;
        for (std::size_t v = 0; v < 400; ++v) same &= same_bits(frames[0][k].data[v], frames[1][k].data[v]);
        INFO("frame " << k);
        CHECK(same);
    }
    // The headers differ in the format line only.
    const auto& a = headers[0].entries();
    const auto& b = headers[1].entries();
    REQUIRE(a.size() == b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
        CHECK(a[k].first == b[k].first);
        if (a[k].first != "format") CHECK(a[k].second == b[k].second);
    }
}

TEST_CASE("trajectory: bad magic is rejected", "[dem][trajectory]") {
    const std::string good = make_stream(false);
    CHECK_THAT(input_error("vibrotemp-counts 1\n" + good.substr(good.find('\n') + 1)),
               Contains("mem.traj:1") && Contains("not a trajectory stream"));
    CHECK_THAT(input_error(""), Contains("empty"));
    CHECK_THAT(input_error("\x89PNG\r\n"), Contains("not a trajectory stream"));
}

TEST_CASE("trajectory: an unknown major version is rejected", "[dem][trajectory]") {
    for (bool binary : {true, false})
        CHECK_THAT(input_error(edited(make_stream(binary), "vibrotemp-trajectory 1", "vibrotemp-trajectory 2")),
                   Contains("mem.traj:1") && Contains("version 2"));
    CHECK_THAT(input_error(edited(make_stream(false), "vibrotemp-trajectory 1", "vibrotemp-trajectory x")),
               Contains("version"));
}

TEST_CASE("trajectory: a malformed header line is rejected, naming the line", "[dem][trajectory]") {
    // Line 4 is "species soft 2 0.5 1"; make it a key without a value.
    CHECK_THAT(input_error(edited(make_stream(true), "species soft 2 0.5 1\n", "species\n")),
               Contains("mem.traj:4") && Contains("malformed header line"));
    CHECK_THAT(input_error(edited(make_stream(false), "seed 1\n", " seed 1\n")), Contains("malformed header line"));
    CHECK_THAT(input_error(edited(make_stream(false), "particles 3", "particles three")), Contains("particles"));
    CHECK_THAT(input_error(edited(make_stream(false), "particle_fields x y vx vy", "particle_fields x z")),
               Contains("particle_fields"));
    // A header that never ends.
    const std::string s = make_stream(false);
    CHECK_THAT(input_error(s.substr(0, s.find("end_header"))), Contains("end_header"));
}

TEST_CASE("trajectory: a header missing a required key is rejected, naming the key", "[dem][trajectory]") {
    for (const std::string key : {"format", "particles", "frames", "sample_dt", "frame_fields", "particle_fields",
                                  "mass", "gravity"}) {
        std::string s = make_stream(true);
        const std::size_t at = s.find("\n" + key + " ");
        REQUIRE(at != std::string::npos);
        s.erase(at + 1, s.find('\n', at + 1) - at);
        INFO(key);
        CHECK_THAT(input_error(s), Contains("'" + key + "'"));
    }
    // Species counts that do not add up to the particles.
    CHECK_THAT(input_error(edited(make_stream(true), "species hard 1", "species hard 2")), Contains("species"));
}

TEST_CASE("trajectory: a truncated body is rejected, or kept with allow_truncated", "[dem][trajectory]") {
    for (bool binary : {true, false}) {
        INFO((binary ? "binary" : "text"));
        const std::string full = make_stream(binary);
        const std::size_t body = full.find("end_header\n") + 11;
        const std::size_t frame_bytes = (full.size() - body) / 3;  // text: about a line
        // Cut inside the third frame, and at the end of the second.
        const std::string cut_partial = full.substr(0, full.size() - frame_bytes / 2);
        const std::string two_frames = binary ? full.substr(0, body + 2 * (16 + 4 * particles * fields))
                                              : full.substr(0, full.rfind('\n', full.size() - 2) + 1);
        for (const std::string& cut : {cut_partial, two_frames}) {
            CHECK_THAT(input_error(cut), Contains("truncated") && Contains("after 2 of 3 frames"));
            File f = stream_of(cut);
            vt::TrajectoryReader r(f.get(), "mem.traj", true);
            vt::Frame frame;
            int n = 0;
            while (r.next(frame)) {
                for (std::size_t v = 0; v < frame.data.size(); ++v) REQUIRE(same_bits(frame.data[v], frames_data[n][v]));
                ++n;
            }
            CHECK(n == 2);
            CHECK(r.truncated());
            CHECK(r.frames_read() == 2);
        }
    }
    // Data beyond the announced frames is an error too.
    CHECK_THAT(input_error(make_stream(true) + "x"), Contains("after the 3 frames"));
}

TEST_CASE("trajectory: a binary frame cut at any byte is a partial frame", "[dem][trajectory]") {
    // The reader takes a frame's t and y_bottom (16 bytes) and its floats in
    // two reads: a cut in either, or between them, is the same partial frame.
    const std::string full = make_stream(true);
    const std::size_t frame = 16 + 4 * particles * fields;
    const std::size_t third = full.size() - frame;
    CHECK_THAT(input_error(full.substr(0, third)), Contains("truncated stream: end of data after 2 of 3 frames"));
    for (std::size_t keep = 1; keep < frame; ++keep) {
        INFO("bytes of the third frame kept: " << keep);
        CHECK_THAT(input_error(full.substr(0, third + keep)),
                   Contains("truncated stream: a partial frame after 2 of 3 frames"));
    }
}

TEST_CASE("trajectory: a non-finite value is rejected, naming the frame and particle", "[dem][trajectory]") {
    std::vector<std::vector<float>> data = frames_data;
    File f = temp_stream();
    vt::TrajectoryWriter w(f.get(), test_header(false), false, particles, fields);
    data[1][5] = std::numeric_limits<float>::quiet_NaN();
    for (int k = 0; k < 3; ++k) w.write(times[k], bottoms[k], data[k].data());
    w.flush();
    CHECK_THAT(input_error(contents(f.get())), Contains("frame 2") && Contains("particle 2") && Contains("non-finite"));
}

TEST_CASE("trajectory: frames held in blocks reach the stream whole, in order, composed in place or copied",
          "[dem][trajectory]") {
    // Enough frames for several of the writer's blocks (about a MiB each),
    // and a last one partly filled: the stream after flush() is the
    // header and every frame, the same bytes whichever way they were given,
    // and position() counts them; before flush() the stream holds whole
    // blocks only.
    for (bool binary : {true, false}) {
        INFO((binary ? "binary" : "text"));
        constexpr long long many = 400;  // particles
        const long long frames = binary ? 4000 : 300;
        vt::Header h = vt::TrajectoryMeta::stream_keys(binary, many, {}, 1, 98, 0.01, frames, false);
        File in_place = temp_stream(), copied = temp_stream();
        vt::TrajectoryWriter a(in_place.get(), h, binary, many, 2), b(copied.get(), h, binary, many, 2);
        const std::size_t header_bytes = contents(in_place.get()).size();
        std::vector<float> data(2 * many);
        for (long long n = 0; n < frames; ++n) {
            for (std::size_t v = 0; v < data.size(); ++v) data[v] = static_cast<float>(n) + 0.001f * v;
            std::memcpy(a.next_frame(), data.data(), data.size() * sizeof(float));
            a.write(0.01 * n, std::sin(0.01 * n));
            b.write(0.01 * n, std::sin(0.01 * n), data.data());
        }
        const std::size_t before = contents(in_place.get()).size();
        CHECK(before > header_bytes);  // some blocks went on their own
        CHECK(before < a.position().bytes);
        a.flush();
        b.flush();
        const std::string sa = contents(in_place.get()), sb = contents(copied.get());
        CHECK(sa == sb);
        CHECK(sa.size() == a.position().bytes);
        CHECK(a.position().frames == frames);
        File back = stream_of(sa);
        vt::TrajectoryReader r(back.get(), "blocks.traj");
        vt::Frame f;
        long long read = 0;
        for (; r.next(f); ++read) {
            REQUIRE(f.t == 0.01 * read);
            REQUIRE(f.data.back() == static_cast<float>(read) + 0.001f * (data.size() - 1));
        }
        CHECK(read == frames);
    }
}
