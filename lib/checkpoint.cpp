#include "checkpoint.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

#include "errors.hpp"
#include "io.hpp"

namespace vt {

static_assert(sizeof(double) == 8, "f64 expected");
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "checkpoint arrays are little-endian; this build assumes a little-endian host"
#endif

static const std::string magic = "vibrotemp-checkpoint";
// "checksum " + 16 hex digits + "\n".
static constexpr std::size_t checksum_line = 9 + 16 + 1;

const std::vector<std::string>& run_control_options() {
    static const std::vector<std::string> o = {"checkpoint", "checkpoint-every", "resume", "stop-after"};
    return o;
}

static std::uint64_t fnv1a(const char* p, std::size_t n, std::uint64_t h = 0xcbf29ce484222325ull) {
    for (std::size_t k = 0; k < n; ++k) {
        h ^= static_cast<unsigned char>(p[k]);
        h *= 0x100000001b3ull;
    }
    return h;
}

static std::string hex(std::uint64_t v) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
    return buf;
}

// The entries that identify a stream: all but the last `command` line.
static std::vector<Header::Entry> identity(const Header& h) {
    std::vector<Header::Entry> e = h.entries();
    for (std::size_t k = e.size(); k > 0; --k)
        if (e[k - 1].first == "command") {
            e.erase(e.begin() + static_cast<std::ptrdiff_t>(k - 1));
            break;
        }
    return e;
}

std::string stream_fingerprint(const Header& stream_header) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (const auto& [k, v] : identity(stream_header)) {
        const std::string line = k + " " + v + "\n";
        h = fnv1a(line.data(), line.size(), h);
    }
    return hex(h);
}

std::string stream_difference(const Header& checkpointed, const Header& current) {
    const auto a = identity(checkpointed), b = identity(current);
    auto line = [](const std::vector<Header::Entry>& e, std::size_t k) {
        return k < e.size() ? "'" + truncate_for_message(e[k].first + " " + e[k].second) + "'"
                            : std::string("nothing");
    };
    for (std::size_t k = 0; k < std::max(a.size(), b.size()); ++k)
        if (k >= a.size() || k >= b.size() || a[k] != b[k]) return line(a, k) + " where this run has " + line(b, k);
    return "";
}

// ---------------------------------------------------------------- writer

CheckpointWriter::CheckpointWriter(const std::string& tool) { keys_.add("tool", tool); }

void CheckpointWriter::add(const std::string& key, const std::string& value) { keys_.add(key, value); }
void CheckpointWriter::add_double(const std::string& key, double value) { keys_.add(key, value); }
void CheckpointWriter::add_int(const std::string& key, long long value) { keys_.add(key, std::to_string(value)); }

template <class T>
void CheckpointWriter::put(const std::string& name, const char* type, const std::vector<T>& v) {
    keys_.add("array", name + " " + type + " " + std::to_string(v.size()));
    if (!v.empty()) data_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

void CheckpointWriter::array(const std::string& name, const std::vector<double>& v) { put(name, "f64", v); }
void CheckpointWriter::array(const std::string& name, const std::vector<std::int32_t>& v) { put(name, "i32", v); }
void CheckpointWriter::array(const std::string& name, const std::vector<std::uint32_t>& v) { put(name, "u32", v); }
void CheckpointWriter::array(const std::string& name, const std::vector<std::uint64_t>& v) { put(name, "u64", v); }

void CheckpointWriter::header(const std::string& name, const Header& h) {
    std::string text;
    for (const auto& [k, v] : h.entries()) text += k + " " + v + "\n";
    keys_.add("array", name + " text " + std::to_string(text.size()));
    data_ += text;
}

void CheckpointWriter::commit(const std::string& path) const {
    std::string out = magic + " " + std::to_string(checkpoint_major) + "\n";
    for (const auto& [k, v] : keys_.entries()) out += k + " " + v + "\n";
    out += "end_header\n";
    out += data_;
    out += "checksum " + hex(fnv1a(out.data(), out.size())) + "\n";

    const std::string tmp = path + ".tmp";
    auto fail = [&](const std::string& what, const std::string& file) {
        throw RuntimeFailure(file + ": " + what + ": " + std::strerror(errno));
    };
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) fail("cannot create the checkpoint", tmp);
    for (std::size_t done = 0; done < out.size();) {
        const ssize_t n = ::write(fd, out.data() + done, out.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            ::close(fd);
            fail("writing the checkpoint failed", tmp);
        }
        done += static_cast<std::size_t>(n);
    }
    // On disk before it replaces the previous one: a crash leaves either.
    if (::fsync(fd) != 0) {
        ::close(fd);
        fail("fsync of the checkpoint failed", tmp);
    }
    if (::close(fd) != 0) fail("closing the checkpoint failed", tmp);
    if (::rename(path.c_str(), (path + ".prev").c_str()) != 0 && errno != ENOENT)
        fail("cannot keep the previous checkpoint as " + path + ".prev", path);
    if (::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot rename the checkpoint to " + path, tmp);
}

// ---------------------------------------------------------------- reader

CheckpointReader::CheckpointReader(const std::string& path, const std::string& tool) : path_(path) {
    InputFile in(path);
    // The magic line first, so that a wrong file (a trajectory of 80 GB) is
    // refused before it is read.
    char first[64];
    const std::size_t got = std::fread(first, 1, sizeof first, in.get());
    const std::string head(first, got);
    const std::size_t eol = head.find('\n');
    const std::string line = head.substr(0, eol);
    if (line.rfind(magic + " ", 0) != 0 || eol == std::string::npos)
        throw InputError(path + ": not a checkpoint: expected '" + magic + " " + std::to_string(checkpoint_major) +
                         "' as the first line, found '" + truncate_for_message(line) + "'");
    const std::string version = line.substr(magic.size() + 1);
    if (parse_int(version.substr(0, version.find('.')), path + ": checkpoint version") != checkpoint_major)
        throw InputError(path + ": unsupported checkpoint version " + truncate_for_message(version) +
                         " (this build reads version " + std::to_string(checkpoint_major) + ")");
    std::string all = head;
    char buf[1 << 16];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, in.get())) > 0;) all.append(buf, n);
    if (std::ferror(in.get())) throw RuntimeFailure(path + ": read error: " + std::strerror(errno));

    const std::string corrupt = path + ": truncated or corrupt checkpoint: ";
    if (all.size() < checksum_line || all.back() != '\n' ||
        all.compare(all.size() - checksum_line, 9, "checksum ") != 0)
        throw InputError(corrupt + "no checksum line at its end (cut short?)");
    const std::size_t body = all.size() - checksum_line;
    if (all.compare(body + 9, 16, hex(fnv1a(all.data(), body))) != 0)
        throw InputError(corrupt + "its checksum does not match its content");

    std::size_t pos = eol + 1, declared = 0;
    for (;;) {
        const std::size_t end = all.find('\n', pos);
        if (end == std::string::npos || end >= body) throw InputError(corrupt + "no end_header line");
        const std::string l = all.substr(pos, end - pos);
        pos = end + 1;
        if (l == "end_header") break;
        const std::size_t sp = l.find(' ');
        if (sp == 0 || sp == std::string::npos)
            throw InputError(corrupt + "malformed line '" + truncate_for_message(l) + "'");
        if (l.compare(0, sp, "array") == 0) {
            Array a;
            std::string count;
            const std::string rest = l.substr(sp + 1);
            const std::size_t s1 = rest.find(' '), s2 = rest.rfind(' ');
            if (s1 == std::string::npos || s1 == s2)
                throw InputError(corrupt + "malformed line '" + truncate_for_message(l) + "'");
            a.name = rest.substr(0, s1);
            a.type = rest.substr(s1 + 1, s2 - s1 - 1);
            const long long n = parse_int(rest.substr(s2 + 1), corrupt + "array " + a.name + " length");
            const std::size_t size = a.type == "f64" || a.type == "u64" ? 8 : a.type == "text" ? 1 : 4;
            if (n < 0 || static_cast<unsigned long long>(n) > body / size)
                throw InputError(corrupt + "array " + a.name + " longer than the file");
            a.count = static_cast<std::size_t>(n);
            a.offset = declared;
            declared += a.count * size;
            arrays_.push_back(a);
        } else {
            keys_.add(l.substr(0, sp), l.substr(sp + 1));
        }
    }
    if (declared != body - pos)
        throw InputError(corrupt + "its arrays declare " + std::to_string(declared) + " bytes, it holds " +
                         std::to_string(body - pos));
    data_ = all.substr(pos, declared);
    const std::string& of = get("tool");
    if (of != tool) throw InputError(path + ": a checkpoint of " + truncate_for_message(of) + ", not of " + tool);
}

const CheckpointReader::Array& CheckpointReader::find(const std::string& name, const char* type,
                                                      std::size_t expected) const {
    for (const Array& a : arrays_)
        if (a.name == name) {
            if (a.type != type) throw InputError(path_ + ": array " + name + " is " + a.type + ", expected " + type);
            if (expected != any && a.count != expected)
                throw InputError(path_ + ": array " + name + " has " + std::to_string(a.count) + " values, expected " +
                                 std::to_string(expected) + " (a checkpoint of another configuration?)");
            return a;
        }
    throw InputError(path_ + ": no array " + name);
}

template <class T>
void CheckpointReader::get_array(const std::string& name, const char* type, std::vector<T>& out,
                                 std::size_t expected) const {
    const Array& a = find(name, type, expected);
    // Into `out` itself: resize keeps the capacity a step loop reserved.
    out.resize(a.count);
    if (a.count) std::memcpy(out.data(), data_.data() + a.offset, a.count * sizeof(T));
}

void CheckpointReader::array(const std::string& name, std::vector<double>& out, std::size_t expected) const {
    get_array(name, "f64", out, expected);
}
void CheckpointReader::array(const std::string& name, std::vector<std::int32_t>& out, std::size_t expected) const {
    get_array(name, "i32", out, expected);
}
void CheckpointReader::array(const std::string& name, std::vector<std::uint32_t>& out, std::size_t expected) const {
    get_array(name, "u32", out, expected);
}
void CheckpointReader::array(const std::string& name, std::vector<std::uint64_t>& out, std::size_t expected) const {
    get_array(name, "u64", out, expected);
}

Header CheckpointReader::header(const std::string& name) const {
    const Array& a = find(name, "text", any);
    const std::string text = data_.substr(a.offset, a.count);
    Header h;
    for (std::size_t pos = 0; pos < text.size();) {
        const std::size_t end = text.find('\n', pos);
        const std::string l = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
        const std::size_t sp = l.find(' ');
        if (end == std::string::npos || sp == 0 || sp == std::string::npos)
            throw InputError(path_ + ": " + name + ": malformed header line '" + truncate_for_message(l) + "'");
        h.add(l.substr(0, sp), l.substr(sp + 1));
        pos = end + 1;
    }
    return h;
}

// ---------------------------------------------------------------- schedule

CheckpointSchedule::CheckpointSchedule(double every, double sample_dt)
    : ratio_(every > 0 && sample_dt > 0 ? every / sample_dt : 0) {}

// The same tolerance as the frame count of a run (simulate.cpp): a multiple
// that falls on a frame up to rounding is that frame.
long long CheckpointSchedule::frame_of(long long k) const {
    return static_cast<long long>(std::ceil(static_cast<double>(k) * ratio_ - 1e-9));
}

bool CheckpointSchedule::due(long long frame) const {
    if (ratio_ <= 0 || frame < 1) return false;
    if (ratio_ <= 1) return true;  // a multiple in every frame interval
    // frame_of is increasing, and frame_of(k) = frame only for k near frame / ratio.
    const long long k0 = static_cast<long long>(std::floor(static_cast<double>(frame) / ratio_));
    for (long long k = std::max(1LL, k0 - 1); k <= k0 + 1; ++k)
        if (frame_of(k) == frame) return true;
    return false;
}

long long first_frame_at(double t, double sample_dt) {
    return t <= 0 ? 0 : static_cast<long long>(std::ceil(t / sample_dt - 1e-9));
}

}  // namespace vt
