#pragma once
// Small I/O helpers shared by the stream and table readers.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace vt {

// An input file opened for reading, or standard input for "-". Closes on
// destruction. Throws InputError naming the path if it cannot be opened.
class InputFile {
public:
    // `large_buffer`: read 1 MiB at a time rather than stdio's 4 KiB. The
    // trajectory readers take ~1 kB frames from a pipe that dem fills 1 MiB
    // at a time (TrajectoryWriter, prepare_stream_stdout): with 4 KiB reads cellify spent 0.08
    // of its 0.19 CPU seconds in read(2), with 1 MiB 0.02 of 0.10.
    explicit InputFile(const std::string& path, bool large_buffer = false);
    ~InputFile();
    InputFile(const InputFile&) = delete;
    InputFile& operator=(const InputFile&) = delete;
    std::FILE* get() const { return f_; }
    const std::string& name() const { return name_; }

private:
    std::FILE* f_;
    std::string name_;
    std::unique_ptr<char[]> buffer_;  // a file's large buffer, freed after it is closed
};

// Reads text lines with a bounded length (hostile input must not make us
// allocate without limit) and keeps the line number for messages.
class LineReader {
public:
    static constexpr std::size_t max_line = 1 << 24;  // 16 MiB
    LineReader(std::FILE* in, std::string name) : in_(in), name_(std::move(name)) {}
    // Next line without its '\n'; false at end of input. Throws InputError
    // on an over-long line or a NUL byte. `complete()` tells whether the
    // line just read ended with '\n' (false for a last line cut short).
    bool next(std::string& line);
    bool complete() const { return complete_; }
    long line_number() const { return line_; }
    std::string where() const { return name_ + ":" + std::to_string(line_); }
    const std::string& name() const { return name_; }

private:
    std::FILE* in_;
    std::string name_;
    long line_ = 0;
    bool complete_ = true;
};

std::string join(const std::vector<std::string>& parts, const std::string& sep);
// At most ~60 printable characters of s, for quoting bad input in messages.
std::string truncate_for_message(const std::string& s);

}  // namespace vt
