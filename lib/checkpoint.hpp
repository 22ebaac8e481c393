#pragma once
// Checkpoint files (docs/formats/checkpoint.md): the complete state of a
// long-running tool (dem, probe, cellify), so that a run stopped by a
// signal, by --stop-after or by a crash continues where it was and writes
// the same bytes as if it had never stopped.
//
// Layout: the magic line "vibrotemp-checkpoint 1", "key value" lines
// (scalars, printed so that they read back exactly) and "array NAME TYPE
// COUNT" lines, "end_header", the declared arrays (little-endian, in the
// order declared, no padding), and a last line "checksum HEX": the FNV-1a 64
// hash of every byte before it. A file cut short or altered fails the
// checksum and is refused.
#include <cstdint>
#include <string>
#include <vector>

#include "header.hpp"

namespace vt {

inline constexpr int checkpoint_major = 1;

// The options that control a run without changing its output (--checkpoint,
// --checkpoint-every, --resume, --stop-after): left out of the command line
// recorded in an output's header, so that a stream or table made in several
// stopped-and-resumed pieces is byte-identical to one made in one go.
const std::vector<std::string>& run_control_options();

// The identity of a stream: FNV-1a 64 (16 hex digits) of its header lines
// "key value\n", the last `command` line left out (a resumed process has its
// own command line; every value that shapes the data is in the other lines).
std::string stream_fingerprint(const Header& stream_header);
// "" when the two headers agree but for their last `command` line, else the
// first difference as "'LINE' where this run has 'LINE'" for a message.
std::string stream_difference(const Header& checkpointed, const Header& current);

class CheckpointWriter {
public:
    // `tool`: the program whose state this is; a checkpoint is resumed by the
    // same program only.
    explicit CheckpointWriter(const std::string& tool);
    void add(const std::string& key, const std::string& value);
    void add_double(const std::string& key, double value);  // read back exactly
    void add_int(const std::string& key, long long value);
    void array(const std::string& name, const std::vector<double>& v);
    void array(const std::string& name, const std::vector<std::int32_t>& v);
    void array(const std::string& name, const std::vector<std::uint32_t>& v);
    void array(const std::string& name, const std::vector<std::uint64_t>& v);
    // A stream or table header, as its "key value" lines.
    void header(const std::string& name, const Header& h);
    // Writes PATH.tmp, fsyncs it, renames an existing PATH to PATH.prev (the
    // previous generation, kept so that the checkpoints of two processes of
    // one pipeline normally have a point in common) and PATH.tmp to PATH.
    // RuntimeFailure naming the file on any I/O error.
    void commit(const std::string& path) const;

private:
    template <class T>
    void put(const std::string& name, const char* type, const std::vector<T>& v);
    Header keys_;
    std::string data_;
};

class CheckpointReader {
public:
    // Reads and verifies the whole file: InputError naming `path` when it is
    // not a checkpoint, has another major version, is truncated or corrupt,
    // or is a checkpoint of another tool than `tool`.
    CheckpointReader(const std::string& path, const std::string& tool);
    const std::string& path() const { return path_; }
    const Header& keys() const { return keys_; }
    const std::string& get(const std::string& key) const { return keys_.get(key, path_); }
    double get_double(const std::string& key) const { return keys_.get_double(key, path_); }
    long long get_int(const std::string& key) const { return keys_.get_int(key, path_); }
    // The named array; InputError when it is missing, of another type, or
    // (expected != any) of another length.
    static constexpr std::size_t any = static_cast<std::size_t>(-1);
    void array(const std::string& name, std::vector<double>& out, std::size_t expected = any) const;
    void array(const std::string& name, std::vector<std::int32_t>& out, std::size_t expected = any) const;
    void array(const std::string& name, std::vector<std::uint32_t>& out, std::size_t expected = any) const;
    void array(const std::string& name, std::vector<std::uint64_t>& out, std::size_t expected = any) const;
    Header header(const std::string& name) const;

private:
    struct Array {
        std::string name, type;
        std::size_t count = 0, offset = 0;  // offset into data_
    };
    const Array& find(const std::string& name, const char* type, std::size_t expected) const;
    template <class T>
    void get_array(const std::string& name, const char* type, std::vector<T>& out, std::size_t expected) const;
    std::string path_;
    Header keys_;
    std::vector<Array> arrays_;
    std::string data_;
};

// The frames after which a periodic checkpoint is due: the first frame at or
// after each multiple k >= 1 of `every` stream time units (frame f is
// f * sample_dt after the first frame), frame ceil(k every / sample_dt).
// dem and cellify compute the same frames from the same --checkpoint-every
// and the stream's sample_dt, so their periodic checkpoints pair up.
class CheckpointSchedule {
public:
    CheckpointSchedule(double every, double sample_dt);  // every <= 0: never
    bool due(long long frame) const;

private:
    long long frame_of(long long k) const;
    double ratio_;  // every / sample_dt; 0: never
};

// The first frame at or after stream time t (frame f is at f * sample_dt):
// where --stop-after stops.
long long first_frame_at(double t, double sample_dt);

}  // namespace vt
