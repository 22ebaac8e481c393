#pragma once
// What the fuzz targets share: the input as a file, since the readers take
// paths (and FILE*s): the bytes go to an anonymous in-memory file (memfd),
// opened again by its name /proc/self/fd/N, each open reading from the start.
// And the one outcome a reader may have besides success: an InputError;
// anything else escapes and libFuzzer reports it as a crash.
#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "errors.hpp"

namespace fuzz {

class MemFile {
public:
    MemFile(const std::uint8_t* data, std::size_t size) : fd_(memfd_create("fuzz", 0)) {
        if (fd_ < 0) std::abort();
        for (std::size_t done = 0; done < size;) {
            const ssize_t n = write(fd_, data + done, size - done);
            if (n <= 0) std::abort();
            done += static_cast<std::size_t>(n);
        }
        path_ = "/proc/self/fd/" + std::to_string(fd_);
    }
    ~MemFile() { close(fd_); }
    MemFile(const MemFile&) = delete;
    MemFile& operator=(const MemFile&) = delete;
    const std::string& path() const { return path_; }

private:
    int fd_;
    std::string path_;
};

// Runs f; an InputError (a refusal) is a valid outcome.
template <class F>
void refusal_allowed(F&& f) {
    try {
        f();
    } catch (const vt::InputError&) {
    }
}

// The same number, NaN equal to NaN: what a text round trip must give back.
inline bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

}  // namespace fuzz
