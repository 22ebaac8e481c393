#pragma once
// A table written by its writer and read back by its reader must give the
// same records: the writers print numbers so that they read back exactly.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "memfile.hpp"

namespace fuzz {

// What write(FILE*) writes, as a file to read back.
template <class Write>
std::string written(Write&& write) {
    char* buf = nullptr;
    std::size_t len = 0;
    std::FILE* out = open_memstream(&buf, &len);
    if (!out) std::abort();
    write(out);
    std::fclose(out);
    std::string s(buf, len);
    std::free(buf);
    return s;
}

// The file of `text` (valid until the next call).
inline const std::string& file_of(const std::string& text) {
    static MemFile* f = nullptr;
    delete f;
    f = new MemFile(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
    return f->path();
}

}  // namespace fuzz
