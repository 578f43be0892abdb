#pragma once
// File helpers the mission tests share: a whole file as text, a fresh output folder.
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "io/read_file.hpp"

namespace fleet::test {

/// The file's text; empty when it cannot be read (the checks on it then fail).
inline std::string slurp(const std::string& path) {
    std::string text;
    sim::read_file(path, text);
    return text;
}

/// FLEET_TEST_OUT_DIR/<tag>, emptied.
inline std::string fresh_dir(const std::string& tag) {
    const std::string dir = std::string(FLEET_TEST_OUT_DIR) + "/" + tag;
    std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str());
    return dir;
}

}  // namespace fleet::test
