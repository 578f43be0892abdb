#pragma once
// What every mission process does alike: stop cleanly on SIGINT/SIGTERM (the loops poll
// stop_requested(), so logs are flushed on the way out), and announce readiness to a
// launcher by creating a file.
#include <csignal>
#include <cstdio>
#include <string>

namespace fleet::sim {

inline volatile std::sig_atomic_t g_stop_requested = 0;

inline void install_stop_handlers() {
    const auto on_signal = [](int) { g_stop_requested = 1; };
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
}

inline bool stop_requested() { return g_stop_requested != 0; }

/// Creates `path` (nothing when empty): "this process is listening".
inline void touch_ready_file(const std::string& path) {
    if (path.empty()) return;
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f != nullptr) std::fclose(f);
}

}  // namespace fleet::sim
