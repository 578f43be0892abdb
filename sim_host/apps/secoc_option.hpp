#pragma once
// --key-file FILE, shared by every process app: SecOC on (firmware/secoc) under the mission's
// key in FILE (sim_host/security/key_file.hpp); without it SecOC is off. Every process of one
// mission needs the same file. A missing or malformed file is an error (the app exits 2).
#include <cstdio>
#include <memory>
#include <string>

#include "apps/cli_args.hpp"
#include "security/key_file.hpp"
#include "secoc/secoc_port.hpp"

namespace fleet::sim {

struct SecOcOption {
    bool on = false;
    core::SecOcKey key{};
};

/// Reads --key-file into out. False, with the reason on stderr, when the option is given
/// without a value or the file is missing, unreadable or not a key.
inline bool read_secoc_option(const CliArgs& args, const char* app, SecOcOption& out) {
    out = SecOcOption{};
    if (!args.has("--key-file")) return true;
    const std::string path = args.get("--key-file");
    if (path.empty() || path.rfind("--", 0) == 0) {
        std::fprintf(stderr, "%s: --key-file needs a file name\n", app);
        return false;
    }
    std::string error;
    if (!load_secoc_key(path, out.key, error)) {
        std::fprintf(stderr, "%s: %s\n", app, error.c_str());
        return false;
    }
    out.on = true;
    return true;
}

/// The port the app talks through: raw, or a SecOcPort over it (kept in holder) when on.
inline hal::CanPort& secoc_port_for(hal::CanPort& raw, const SecOcOption& opt,
                                    std::unique_ptr<secoc::SecOcPort>& holder) {
    if (!opt.on) return raw;
    holder = std::make_unique<secoc::SecOcPort>(raw, opt.key);
    return *holder;
}

/// One line at exit: what SecOC authenticated and dropped (nothing when off).
inline void print_secoc_counters(const char* who, const secoc::SecOcPort* port) {
    if (port == nullptr) return;
    const secoc::SecOcCounters& c = port->secoc_counters();
    std::printf("%s: SecOC sent %u protected, authenticated %u, rejected %u (unauthenticated %u, bad MAC %u, "
                "stale %u, duplicate %u, orphan authenticator %u, malformed %u)\n",
                who, c.tx_protected, c.rx_authentic, c.rejected(), c.rejected_unauthenticated, c.rejected_bad_mac,
                c.rejected_stale, c.rejected_duplicate, c.rejected_orphan_auth, c.rejected_malformed);
}

}  // namespace fleet::sim
