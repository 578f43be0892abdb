#pragma once
// File helpers the mission tests share: a whole file as text, a fresh output folder.
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace fleet::test {

inline std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// FLEET_TEST_OUT_DIR/<tag>, emptied.
inline std::string fresh_dir(const std::string& tag) {
    const std::string dir = std::string(FLEET_TEST_OUT_DIR) + "/" + tag;
    std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str());
    return dir;
}

}  // namespace fleet::test
