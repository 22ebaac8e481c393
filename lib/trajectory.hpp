#pragma once
// The trajectory stream (dem, probe -> cellify), SPEC section 5 and
// docs/formats.md. A text header of "key value" lines between the magic line
// "vibrotemp-trajectory 1" and "end_header", then `frames` frames, binary
// (little-endian f64 t, f64 y_bottom, per particle its fields as f32) or text
// (one line per frame, the same numbers).
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "header.hpp"

namespace vt {

inline constexpr int trajectory_major = 1;

// Bounds a reader puts on a header (docs/formats/trajectory.md), so that a
// hostile one cannot ask for absurd buffers or overflow the tools' frame
// arithmetic: as many particles as a scene may have, and 10^15 frames (30
// years at a million frames a second).
inline constexpr long long max_particles = 1'000'000;
inline constexpr long long max_frames = 1'000'000'000'000'000;

struct SpeciesInfo {
    std::string name;
    long long count = 0;
    double radius = 0.5;
    double mass = 1.0;
};

// A cell with an external force (probe): cell (i,j), 1-based, direction
// (ex,ey), magnitude f_over_mg * mass * gravity.
struct ForceCell {
    int i = 0, j = 0;
    double ex = 0, ey = 0, f_over_mg = 0;
};
std::string format_force_cell(const ForceCell& c);
// (ex, ey) is a unit vector within 1e-6, the direction of a force_cell line
// or of the flow table's e_perp (both written to full precision).
bool unit_direction(double ex, double ey);
ForceCell parse_force_cell(const std::string& value, const std::string& where);

// What a reader knows of a stream: the typed keys it requires, plus the
// whole header (scene.*, seed, force_cell, provenance) to carry forward.
struct TrajectoryMeta {
    Header header;  // every line between the magic line and end_header, in order
    bool binary = true;
    long long particles = 0;
    long long frames = 0;
    double sample_dt = 0;
    double mass = 1, gravity = 0;
    bool velocities = false;        // particle_fields x y vx vy
    std::vector<SpeciesInfo> species;  // particles are ordered by species
    std::vector<ForceCell> forced;

    int fields() const { return velocities ? 4 : 2; }
    // Builds the header lines for the typed fields (format .. particle_fields);
    // writers then append scene.*, seed, force_cell and provenance.
    static Header stream_keys(bool binary, long long particles, const std::vector<SpeciesInfo>& species,
                              double mass, double gravity, double sample_dt, long long frames,
                              bool velocities);
};

// One frame: time, bottom height, then particles*fields floats (x y [vx vy]
// per particle, lab frame).
struct Frame {
    double t = 0, y_bottom = 0;
    std::vector<float> data;
};

// How far a stream has got: its complete frames, and its bytes up to the
// end of the last of them (header included). A checkpoint records it, so
// that a resumed writer or reader continues the same stream.
struct StreamPosition {
    long long frames = 0;
    std::uint64_t bytes = 0;
};

// Frames are composed in a block of the writer's own (about a MiB) and
// handed to the stream when the block is full, at flush(), and when the
// writer goes (then without a word on an error: call flush() at the end).
// A binary frame may be composed in place (next_frame(), then write(t,
// y_bottom)), which copies nothing: handed to an unbuffered stream
// (prepare_stream_stdout), the block goes to write(2) as it is.
class TrajectoryWriter {
public:
    // Writes the header at once: "vibrotemp-trajectory 1", the entries, "end_header".
    TrajectoryWriter(std::FILE* out, const Header& header, bool binary, long long particles, int fields);
    // Continues a stream that an earlier process wrote up to `at` (dem
    // --resume): writes nothing before the next frame.
    TrajectoryWriter(std::FILE* out, bool binary, long long particles, int fields, StreamPosition at);
    ~TrajectoryWriter();
    TrajectoryWriter(const TrajectoryWriter&) = delete;
    TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;
    // Where the next frame's particles*fields floats go, to be followed by
    // write(t, y_bottom).
    float* next_frame();
    void write(double t, double y_bottom);
    // A frame from `data` (a copy).
    void write(double t, double y_bottom, const float* data);
    // The frames written so far to the stream; throws RuntimeFailure if it
    // refuses them.
    void flush();
    long long frames_written() const { return written_; }
    StreamPosition position() const { return {written_, bytes_}; }

private:
    std::FILE* out_;
    bool binary_;
    std::size_t values_;
    std::size_t frame_bytes_;  // the most one frame takes in the block
    long long written_ = 0;
    std::uint64_t bytes_ = 0;
    std::vector<char> block_;
    std::size_t held_ = 0;     // bytes of the block not yet handed to the stream
    std::vector<float> text_;  // a text frame's values, before formatting
};

class TrajectoryReader {
public:
    // Reads and validates the header. `name` is used in messages. With
    // allow_truncated, a stream that ends early yields its complete frames
    // (truncated() tells afterwards); without, it is an InputError.
    TrajectoryReader(std::FILE* in, std::string name, bool allow_truncated = false);
    // Continues a stream whose header and frames up to `at` an earlier
    // process read (cellify --resume): `in` holds the bytes after at.bytes.
    TrajectoryReader(std::FILE* in, std::string name, Header header, StreamPosition at, bool allow_truncated);
    const TrajectoryMeta& meta() const { return meta_; }
    // After the last complete frame read.
    StreamPosition position() const { return {read_, bytes_}; }
    const std::string& name() const { return name_; }
    // Next frame into `f` (its data resized once); false after the last one.
    bool next(Frame& f);
    long long frames_read() const { return read_; }
    bool truncated() const { return truncated_; }

private:
    bool next_binary(Frame& f);
    bool next_text(Frame& f);
    bool end_early(const std::string& detail);  // false, or throws without --allow-truncated
    void interpret_header();                    // meta_ from meta_.header
    std::FILE* in_;
    std::string name_;
    bool allow_truncated_;
    TrajectoryMeta meta_;
    long long read_ = 0;
    std::uint64_t bytes_ = 0;
    long header_lines_ = 0;
    bool truncated_ = false;
    std::size_t frame_bytes_ = 0;  // of a binary frame: t, y_bottom, the floats
    std::string line_;
};

}  // namespace vt
