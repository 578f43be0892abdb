#pragma once
// Tiny "--key value" command-line reader shared by the simulator apps.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace fleet::sim {

class CliArgs {
public:
    CliArgs(int argc, char** argv) : argc_(argc), argv_(argv) {}

    /// Value of --key, or fallback.
    std::string get(const char* key, const char* fallback = "") const {
        for (int i = 1; i + 1 < argc_; ++i) {
            if (std::strcmp(argv_[i], key) == 0) return argv_[i + 1];
        }
        return fallback;
    }
    long number(const char* key, long fallback) const {
        const std::string v = get(key);
        return v.empty() ? fallback : std::strtol(v.c_str(), nullptr, 10);
    }
    bool has(const char* key) const {
        for (int i = 1; i < argc_; ++i) {
            if (std::strcmp(argv_[i], key) == 0) return true;
        }
        return false;
    }

private:
    int argc_;
    char** argv_;
};

}  // namespace fleet::sim
