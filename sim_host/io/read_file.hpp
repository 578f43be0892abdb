#pragma once
// The one whole-file reader of the host programs, tools and tests.
#include <fstream>
#include <sstream>
#include <string>

namespace fleet::sim {

/// The file's bytes, unchanged (binary: no newline translation). False when it cannot be
/// opened or read; `out` is then empty.
inline bool read_file(const std::string& path, std::string& out) {
    out.clear();
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (in.bad()) return false;
    out = bytes.str();
    return true;
}

}  // namespace fleet::sim
