#include "trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "clones.hpp"
#include "errors.hpp"
#include "io.hpp"

namespace vt {

static_assert(sizeof(float) == 4 && sizeof(double) == 8, "f32/f64 expected");
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "the binary trajectory format is little-endian; this build assumes a little-endian host"
#endif

// A header longer than this is taken for a stream without end_header.
static constexpr long max_header_lines = 100'000;

// Whether some of the n floats is an infinity or a NaN (all exponent bits
// set), from the bit patterns, which vectorise where floating-point
// comparisons would not; compiled for AVX2 and AVX-512 too (clones.hpp).
VT_VECTOR_CLONES static bool any_non_finite(const float* p, std::size_t n) {
    std::uint32_t bad = 0;
    for (std::size_t k = 0; k < n; ++k) {
        std::uint32_t bits;
        std::memcpy(&bits, p + k, sizeof bits);
        bad |= (bits & 0x7f800000u) == 0x7f800000u;
    }
    return bad != 0;
}

std::string format_force_cell(const ForceCell& c) {
    return std::to_string(c.i) + " " + std::to_string(c.j) + " " + format_double(c.ex) + " " +
           format_double(c.ey) + " " + format_double(c.f_over_mg);
}

bool unit_direction(double ex, double ey) { return std::fabs(std::hypot(ex, ey) - 1) <= 1e-6; }

ForceCell parse_force_cell(const std::string& value, const std::string& where) {
    std::istringstream in(value);
    std::string a, b, c, d, e, extra;
    if (!(in >> a >> b >> c >> d >> e) || (in >> extra))
        throw InputError(where + ": force_cell expects 'i j ex ey f_over_mg', found '" +
                         truncate_for_message(value) + "'");
    ForceCell fc;
    fc.i = parse_int32(a, where + ": force_cell i");
    fc.j = parse_int32(b, where + ": force_cell j");
    fc.ex = parse_double(c, where + ": force_cell ex");
    fc.ey = parse_double(d, where + ": force_cell ey");
    fc.f_over_mg = parse_double(e, where + ": force_cell f_over_mg");
    if (std::isnan(fc.ex) || std::isnan(fc.ey) || std::isnan(fc.f_over_mg))
        throw InputError(where + ": force_cell has a nan value");
    return fc;
}

Header TrajectoryMeta::stream_keys(bool binary, long long particles,
                                   const std::vector<SpeciesInfo>& species, double mass,
                                   double gravity, double sample_dt, long long frames,
                                   bool velocities) {
    Header h;
    h.add("format", binary ? "binary" : "text");
    h.add("particles", std::to_string(particles));
    for (const auto& s : species)
        h.add("species", s.name + " " + std::to_string(s.count) + " " + format_double(s.radius) + " " +
                             format_double(s.mass));
    h.add("mass", mass);
    h.add("gravity", gravity);
    h.add("sample_dt", sample_dt);
    h.add("frames", std::to_string(frames));
    h.add("frame_fields", "t y_bottom");
    h.add("particle_fields", velocities ? "x y vx vy" : "x y");
    return h;
}

// ---------------------------------------------------------------- writer

// A block holds as many whole frames as fit in this (at least one).
static constexpr std::size_t block_bytes = 1 << 20;

TrajectoryWriter::TrajectoryWriter(std::FILE* out, const Header& header, bool binary,
                                   long long particles, int fields)
    : TrajectoryWriter(out, binary, particles, fields, StreamPosition{}) {
    std::string text = "vibrotemp-trajectory " + std::to_string(trajectory_major) + "\n";
    for (const auto& [k, v] : header.entries()) text += k + " " + v + "\n";
    text += "end_header\n";
    if (std::fwrite(text.data(), 1, text.size(), out_) != text.size())
        throw RuntimeFailure("writing the trajectory failed");
    bytes_ = text.size();
}

TrajectoryWriter::TrajectoryWriter(std::FILE* out, bool binary, long long particles, int fields, StreamPosition at)
    : out_(out), binary_(binary), values_(static_cast<std::size_t>(particles) * fields), written_(at.frames),
      bytes_(at.bytes) {
    // A text frame: two %.17g and a space and %.9g per value, each under 32 bytes.
    frame_bytes_ = binary ? 16 + 4 * values_ : 32 * (values_ + 2);
    block_.resize(std::max(block_bytes / frame_bytes_, std::size_t{1}) * frame_bytes_);
    if (!binary) text_.resize(values_);
}

TrajectoryWriter::~TrajectoryWriter() {
    // Past an error (the run failed, an exception is on its way): the
    // frames so far, for what the reader makes of a stream cut short.
    if (held_) (void)fwrite_unlocked(block_.data(), 1, held_, out_);
}

float* TrajectoryWriter::next_frame() {
    return binary_ ? reinterpret_cast<float*>(block_.data() + held_ + 16) : text_.data();
}

void TrajectoryWriter::write(double t, double y_bottom) {
    char* p = block_.data() + held_;
    if (binary_) {
        // t and y_bottom before the floats next_frame() took.
        const double head[2] = {t, y_bottom};
        std::memcpy(p, head, sizeof head);
        p += frame_bytes_;
    } else {
        p += std::snprintf(p, 64, "%.17g %.17g", t, y_bottom);
        for (std::size_t k = 0; k < values_; ++k)
            p += std::snprintf(p, 32, " %.9g", static_cast<double>(text_[k]));  // 9 digits: f32 round-trip
        *p++ = '\n';
    }
    const std::size_t n = static_cast<std::size_t>(p - (block_.data() + held_));
    held_ += n;
    bytes_ += n;
    ++written_;
    if (block_.size() - held_ < frame_bytes_) flush();
}

void TrajectoryWriter::write(double t, double y_bottom, const float* data) {
    std::memcpy(next_frame(), data, 4 * values_);
    write(t, y_bottom);
}

void TrajectoryWriter::flush() {
    // Unlocked: the writer is the stream's only user (as the reader).
    if (held_ && fwrite_unlocked(block_.data(), 1, held_, out_) != held_)
        throw RuntimeFailure("writing the trajectory failed");
    held_ = 0;
}

// ---------------------------------------------------------------- reader

TrajectoryReader::TrajectoryReader(std::FILE* in, std::string name, bool allow_truncated)
    : in_(in), name_(std::move(name)), allow_truncated_(allow_truncated) {
    LineReader lines(in_, name_);
    std::string line;
    if (!lines.next(line)) throw InputError(name_ + ": empty input, expected a trajectory stream");
    bytes_ = line.size() + 1;
    const std::string magic = "vibrotemp-trajectory";
    if (line.rfind(magic + " ", 0) != 0)
        throw InputError(lines.where() + ": not a trajectory stream: expected '" + magic +
                         " 1' as the first line, found '" + truncate_for_message(line) + "'");
    {
        std::string ver = line.substr(magic.size() + 1);
        long long major = parse_int(ver.substr(0, ver.find('.')), lines.where() + ": version");
        if (major != trajectory_major)
            throw InputError(lines.where() + ": unsupported trajectory version " + ver +
                             " (this build reads version " + std::to_string(trajectory_major) + ")");
    }
    bool ended = false;
    while (lines.next(line)) {
        if (!lines.complete()) break;
        bytes_ += line.size() + 1;
        if (line == "end_header") {
            ended = true;
            break;
        }
        if (lines.line_number() > max_header_lines)
            throw InputError(lines.where() + ": header longer than " + std::to_string(max_header_lines) +
                             " lines (no end_header?)");
        std::size_t sp = line.find(' ');
        if (line.empty() || sp == 0 || sp == std::string::npos || sp + 1 == line.size())
            throw InputError(lines.where() + ": malformed header line '" + truncate_for_message(line) +
                             "' (expected 'key value')");
        meta_.header.add(line.substr(0, sp), line.substr(sp + 1));
    }
    if (!ended) throw InputError(name_ + ": header ends before 'end_header' (truncated header)");
    header_lines_ = lines.line_number();
    interpret_header();
}

TrajectoryReader::TrajectoryReader(std::FILE* in, std::string name, Header header, StreamPosition at,
                                   bool allow_truncated)
    : in_(in), name_(std::move(name)), allow_truncated_(allow_truncated), read_(at.frames), bytes_(at.bytes) {
    meta_.header = std::move(header);
    header_lines_ = static_cast<long>(meta_.header.entries().size()) + 2;  // with the magic line and end_header
    interpret_header();
    if (read_ < 0 || read_ > meta_.frames)
        throw InputError(name_ + ": resumed after frame " + std::to_string(read_) + " of a stream of " +
                         std::to_string(meta_.frames));
}

void TrajectoryReader::interpret_header() {
    const Header& h = meta_.header;
    const std::string where = name_;
    const std::string& format = h.get("format", where);
    if (format != "binary" && format != "text")
        throw InputError(where + ": header key 'format': expected 'binary' or 'text', found '" +
                         truncate_for_message(format) + "'");
    meta_.binary = format == "binary";
    meta_.particles = h.get_int("particles", where);
    if (meta_.particles < 1 || meta_.particles > max_particles)
        throw InputError(where + ": header key 'particles': expected 1.." + std::to_string(max_particles) +
                         ", found " + std::to_string(meta_.particles));
    meta_.frames = h.get_int("frames", where);
    if (meta_.frames < 0 || meta_.frames > max_frames)
        throw InputError(where + ": header key 'frames': expected 0.." + std::to_string(max_frames) + ", found " +
                         std::to_string(meta_.frames));
    meta_.sample_dt = h.get_double("sample_dt", where);
    if (!(meta_.sample_dt > 0)) throw InputError(where + ": header key 'sample_dt' must be > 0");
    meta_.mass = h.get_double("mass", where);
    if (!(meta_.mass > 0)) throw InputError(where + ": header key 'mass' must be > 0");
    meta_.gravity = h.get_double("gravity", where);
    if (!(meta_.gravity >= 0)) throw InputError(where + ": header key 'gravity' must be >= 0");
    if (h.get("frame_fields", where) != "t y_bottom")
        throw InputError(where + ": header key 'frame_fields': expected 't y_bottom', found '" +
                         truncate_for_message(h.get("frame_fields", where)) + "'");
    const std::string& pf = h.get("particle_fields", where);
    if (pf == "x y vx vy") meta_.velocities = true;
    else if (pf != "x y")
        throw InputError(where + ": header key 'particle_fields': expected 'x y' or 'x y vx vy', found '" +
                         truncate_for_message(pf) + "'");
    long long total = 0;
    for (const auto& s : h.all("species")) {
        std::istringstream in(s);
        SpeciesInfo sp;
        std::string count, radius, mass, extra;
        if (!(in >> sp.name >> count) )
            throw InputError(where + ": header key 'species': expected 'NAME COUNT [RADIUS MASS]', found '" +
                             truncate_for_message(s) + "'");
        sp.count = parse_int(count, where + ": species " + sp.name + " count");
        if (in >> radius) sp.radius = parse_double(radius, where + ": species " + sp.name + " radius");
        if (in >> mass) sp.mass = parse_double(mass, where + ": species " + sp.name + " mass");
        if (sp.count < 0 || sp.count > max_particles)
            throw InputError(where + ": species " + sp.name + ": count out of range");
        total += sp.count;
        meta_.species.push_back(sp);
    }
    if (!meta_.species.empty() && total != meta_.particles)
        throw InputError(where + ": species counts add up to " + std::to_string(total) + ", header says " +
                         std::to_string(meta_.particles) + " particles");
    for (const auto& fc : h.all("force_cell")) meta_.forced.push_back(parse_force_cell(fc, where));

    frame_bytes_ = meta_.binary ? 16 + 4 * static_cast<std::size_t>(meta_.particles) * meta_.fields() : 0;
}

bool TrajectoryReader::next(Frame& f) {
    if (read_ == meta_.frames) {
        int c = std::getc(in_);
        if (c != EOF)
            throw InputError(name_ + ": data after the " + std::to_string(meta_.frames) +
                             " frames the header announces");
        return false;
    }
    f.data.resize(static_cast<std::size_t>(meta_.particles) * meta_.fields());
    bool ok = meta_.binary ? next_binary(f) : next_text(f);
    if (!ok) return false;
    // Non-finite values would silently poison every count downstream.
    const bool finite = std::isfinite(f.t) && std::isfinite(f.y_bottom);
    if (!finite || any_non_finite(f.data.data(), f.data.size())) {
        std::size_t k = 0;
        while (k < f.data.size() && std::isfinite(f.data[k])) ++k;
        throw InputError(name_ + ": frame " + std::to_string(read_ + 1) + ": non-finite value" +
                         (finite ? " for particle " + std::to_string(k / meta_.fields() + 1) : " of t or y_bottom"));
    }
    ++read_;
    bytes_ += meta_.binary ? frame_bytes_ : line_.size() + 1;
    return true;
}

bool TrajectoryReader::end_early(const std::string& detail) {
    std::string msg = name_ + ": truncated stream: " + detail + " after " + std::to_string(read_) + " of " +
                      std::to_string(meta_.frames) + " frames";
    if (!allow_truncated_) throw InputError(msg + " (use --allow-truncated to keep the complete frames)");
    truncated_ = true;
    return false;
}

bool TrajectoryReader::next_binary(Frame& f) {
    // t and y_bottom, then the floats straight into the frame: one copy out
    // of stdio's buffer, not two; unlocked (as LineReader's getc_unlocked),
    // the reader being the stream's only user: fread's lock cost as much as
    // the copy.
    unsigned char head[16];
    std::size_t got = fread_unlocked(head, 1, sizeof head, in_);
    if (got == sizeof head) got += fread_unlocked(f.data.data(), 1, frame_bytes_ - sizeof head, in_);
    if (got != frame_bytes_) {
        if (std::ferror(in_)) throw RuntimeFailure(name_ + ": read error");
        return end_early(got == 0 ? "end of data" : "a partial frame");
    }
    std::memcpy(&f.t, head, 8);
    std::memcpy(&f.y_bottom, head + 8, 8);
    return true;
}

bool TrajectoryReader::next_text(Frame& f) {
    LineReader lines(in_, name_);
    if (!lines.next(line_)) return end_early("end of data");
    const long lineno = header_lines_ + read_ + 1;
    if (!lines.complete()) return end_early("a partial last line");
    const char* p = line_.c_str();
    char* end = nullptr;
    auto fail = [&](const char* what) -> InputError {
        return InputError(name_ + ":" + std::to_string(lineno) + ": frame " + std::to_string(read_ + 1) +
                          ": " + what + " (expected " + std::to_string(2 + f.data.size()) + " numbers)");
    };
    f.t = std::strtod(p, &end);
    if (end == p) throw fail("bad or missing time");
    p = end;
    f.y_bottom = std::strtod(p, &end);
    if (end == p) throw fail("bad or missing y_bottom");
    p = end;
    for (auto& v : f.data) {
        v = std::strtof(p, &end);
        if (end == p) throw fail("too few or malformed particle values");
        p = end;
    }
    while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
    if (*p != '\0') throw fail("extra values at the end of the line");
    return true;
}

}  // namespace vt
