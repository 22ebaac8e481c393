#include "io.hpp"

#include <cerrno>
#include <cstring>

#include "errors.hpp"

namespace vt {

InputFile::InputFile(const std::string& path, bool large_buffer) : f_(nullptr), name_(path) {
    constexpr std::size_t large = std::size_t{1} << 20;
    if (path == "-") {
        f_ = stdin;
        name_ = "<stdin>";
        // stdin outlives this object, so its buffer is static.
        static char stdin_buffer[large];
        if (large_buffer) std::setvbuf(f_, stdin_buffer, _IOFBF, large);
        return;
    }
    f_ = std::fopen(path.c_str(), "rb");
    if (!f_) throw InputError(path + ": cannot open: " + std::strerror(errno));
    if (!large_buffer) return;
    buffer_.reset(new char[large]);
    std::setvbuf(f_, buffer_.get(), _IOFBF, large);
}

InputFile::~InputFile() {
    if (f_ && f_ != stdin) std::fclose(f_);
}

bool LineReader::next(std::string& line) {
    line.clear();
    int c;
    while ((c = getc_unlocked(in_)) != EOF) {
        if (c == '\n') {
            ++line_;
            complete_ = true;
            return true;
        }
        if (c == '\0') throw InputError(name_ + ":" + std::to_string(line_ + 1) + ": NUL byte in a text line (binary data?)");
        if (line.size() >= max_line)
            throw InputError(name_ + ":" + std::to_string(line_ + 1) + ": line longer than " +
                             std::to_string(max_line) + " bytes");
        line.push_back(static_cast<char>(c));
    }
    if (std::ferror(in_)) throw RuntimeFailure(name_ + ": read error: " + std::strerror(errno));
    if (line.empty()) return false;
    ++line_;
    complete_ = false;
    return true;
}

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
    std::string out;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        if (i) out += sep;
        out += parts[i];
    }
    return out;
}

std::string truncate_for_message(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (out.size() >= 60) return out + "...";
        unsigned char u = static_cast<unsigned char>(c);
        out += (u >= 32 && u < 127) ? c : '?';
    }
    return out;
}

}  // namespace vt
