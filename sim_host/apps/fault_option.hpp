#pragma once
// --faults SPEC, shared by the simulator, the vehicle nodes and the monitor over SocketCAN:
// faults injected into what the process receives (sim_host/faults), drawn from a stream of
// the spec's seed mixed with the process's role and index. Off without the option. A bad
// SPEC is an error (the app exits 2). The bus recorder takes no faults: it records the bus.
#include <cstdio>
#include <memory>
#include <string>

#include "apps/cli_args.hpp"
#include "core/codec_status.hpp"
#include "faults/fault_injecting_port.hpp"
#include "faults/fault_spec.hpp"

namespace fleet::sim {

struct FaultOption {
    bool on = false;
    hal::loopback::FaultRates rates{};
};

/// Reads --faults into out, seeded for (role, index). False, with the reason on stderr, on a bad spec.
inline bool read_fault_option(const CliArgs& args, const char* app, const std::string& role, long index,
                              FaultOption& out) {
    out = FaultOption{};
    if (!args.has("--faults")) return true;
    std::string error;
    if (!parse_fault_spec(args.get("--faults"), out.rates, error)) {
        std::fprintf(stderr, "%s: %s\n", app, error.c_str());
        return false;
    }
    out.rates.seed = fault_seed_for(out.rates.seed, role, index);
    out.on = true;
    return true;
}

/// The port the app receives through: raw, or a FaultInjectingPort over it (kept in holder).
inline hal::CanPort& fault_port_for(hal::CanPort& raw, const hal::Clock& clock, const FaultOption& opt,
                                    std::unique_ptr<FaultInjectingPort>& holder) {
    if (!opt.on) return raw;
    holder = std::make_unique<FaultInjectingPort>(raw, clock, opt.rates);
    return *holder;
}

/// One line at exit: what was injected into this process's deliveries and how many frames the
/// process rejected for a bad CRC (each corrupted delivery it decodes is one; nothing when off).
inline void print_fault_counters(const char* who, const FaultInjectingPort* port, const core::RejectCounters& rejects) {
    if (port == nullptr) return;
    const hal::loopback::FaultCounts& c = port->fault_counts();
    std::printf("%s: faults injected into %llu deliveries: lost %llu, corrupted %llu, duplicated %llu, "
                "delayed %llu, reordered %llu; served %llu (%llu early), %llu of them corrupted; "
                "rejected for a bad CRC %u\n",
                who, static_cast<unsigned long long>(c.draws), static_cast<unsigned long long>(c.lost),
                static_cast<unsigned long long>(c.corrupted), static_cast<unsigned long long>(c.duplicated),
                static_cast<unsigned long long>(c.delayed), static_cast<unsigned long long>(c.reordered),
                static_cast<unsigned long long>(port->served()), static_cast<unsigned long long>(port->served_early()),
                static_cast<unsigned long long>(port->corrupted_served()),
                rejects.count(core::CodecStatus::BadCrc));
}

}  // namespace fleet::sim
