#pragma once
// The text form of fault rates, as the apps take it (--faults):
//   loss=0.05,corrupt=0.01,duplicate=0.01,delay=0.02,delay_max_ms=3,reorder=0.01,seed=7
// Every key is optional (default 0, seed 1); rates in [0, 1], delay_max_ms in [0, 1000]. A
// delay rate needs delay_max_ms > 0.
#include <cstdint>
#include <string>

#include "hal/loopback/fault_model.hpp"

namespace fleet::sim {

/// Parses text into out. False with the reason in error (out unchanged).
bool parse_fault_spec(const std::string& text, hal::loopback::FaultRates& out, std::string& error);

/// The rates as parse_fault_spec reads them back (for logs and reports).
std::string format_fault_spec(const hal::loopback::FaultRates& rates);

/// One process's stream: the mission's seed mixed with the node's role and index, so every
/// receiver draws independently and a rerun draws the same.
std::uint64_t fault_seed_for(std::uint64_t mission_seed, const std::string& role, long index);

}  // namespace fleet::sim
