// fleet_mission_inproc --scenario FILE --out DIR [--seed N] [--key-file FILE] [--faults SPEC]
// The whole mission in one process over the loopback bus, in lockstep. --faults: loss,
// corruption and duplication per delivery (sim_host/faults/fault_spec.hpp); delay and
// reordering need the vcan processes (tools/mission_on_bus --faults).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "faults/fault_spec.hpp"
#include "inproc/inproc_mission.hpp"
#include "security/key_file.hpp"

int main(int argc, char** argv) {
    std::string scenario_path, out_dir;
    std::string key_file, faults;
    long seed = -1;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--scenario")) scenario_path = argv[i + 1];
        else if (!std::strcmp(argv[i], "--out")) out_dir = argv[i + 1];
        else if (!std::strcmp(argv[i], "--key-file")) key_file = argv[i + 1];
        else if (!std::strcmp(argv[i], "--faults")) faults = argv[i + 1];
        else if (!std::strcmp(argv[i], "--seed")) seed = std::strtol(argv[i + 1], nullptr, 10);
        else {
            std::fprintf(stderr, "fleet_mission_inproc: unknown option %s\n", argv[i]);
            return 2;
        }
    }
    if (argc % 2 == 0) {  // a trailing option without its value (e.g. --key-file) must not be ignored
        std::fprintf(stderr, "fleet_mission_inproc: %s needs a value\n", argv[argc - 1]);
        return 2;
    }
    if (scenario_path.empty()) {
        std::fprintf(stderr, "usage: fleet_mission_inproc --scenario FILE [--out DIR] [--seed N]\n");
        return 2;
    }
    fleet::sim::Scenario s;
    std::string error;
    if (!fleet::sim::load_scenario(scenario_path, s, error)) {
        std::fprintf(stderr, "fleet_mission_inproc: %s\n", error.c_str());
        return 2;
    }
    if (seed >= 0) s.seed = static_cast<std::uint32_t>(seed);
    std::error_code ec;
    if (!out_dir.empty()) std::filesystem::create_directories(out_dir, ec);
    fleet::sim::InProcessOptions opt;
    opt.out_dir = out_dir;
    if (!key_file.empty()) {  // SecOC on: every port under the mission's key (firmware/secoc)
        if (!fleet::sim::load_secoc_key(key_file, opt.secoc_key, error)) {
            std::fprintf(stderr, "fleet_mission_inproc: %s\n", error.c_str());
            return 2;
        }
        opt.secoc = true;
    }
    if (!faults.empty()) {
        if (!fleet::sim::parse_fault_spec(faults, opt.faults, error)) {
            std::fprintf(stderr, "fleet_mission_inproc: %s\n", error.c_str());
            return 2;
        }
        if (opt.faults.delay > 0.0 || opt.faults.reorder > 0.0) {
            std::fprintf(stderr, "fleet_mission_inproc: --faults: the loopback bus delivers in arbitration order; delay "
                                 "and reorder run over vcan (tools/mission_on_bus --faults)\n");
            return 2;
        }
    }
    fleet::sim::InProcessMission mission(s, opt);
    fleet::sim::MissionResult r;
    if (!mission.run(r, error)) {
        std::fprintf(stderr, "fleet_mission_inproc: %s\n", error.c_str());
        return 1;
    }
    std::printf("fleet_mission_inproc: %s seed %u: %d ticks in %.2f s (%.0fx real time), %llu frames sent, "
                "%llu missing\n",
                s.name.c_str(), s.seed, r.ticks, r.wall_s, r.ticks * s.tick_period_ms / 1000.0 / r.wall_s,
                static_cast<unsigned long long>(r.sim.frames_sent),
                static_cast<unsigned long long>(r.sim.missing_frames));
    if (opt.secoc) {
        std::printf("fleet_mission_inproc: SecOC sent %u protected, authenticated %u, rejected %u\n",
                    r.secoc.tx_protected, r.secoc.rx_authentic, r.secoc.rejected());
    }
    if (!faults.empty()) {
        std::printf("fleet_mission_inproc: faults %s: %llu deliveries lost, %llu corrupted (%llu rejected for a bad "
                    "CRC), %llu duplicated; %u nodes declared lost\n",
                    fleet::sim::format_fault_spec(opt.faults).c_str(),
                    static_cast<unsigned long long>(r.bus.faults_lost),
                    static_cast<unsigned long long>(r.bus.faults_corrupted),
                    static_cast<unsigned long long>(r.rejected_bad_crc),
                    static_cast<unsigned long long>(r.bus.faults_duplicated), r.sim.nodes_lost_total);
    }
    return 0;
}
