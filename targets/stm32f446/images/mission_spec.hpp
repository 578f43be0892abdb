#pragma once
// The monitor image's compiled spec: specs/phi.sastl with the scenario's constants,
// restricted to FLEET_STM32F446_MONITOR_FORMULAS, generated at build time by tools/spec_table
// (mission_spec_table.cpp in the build tree). In flash.
#include "monitor/compiled_spec.hpp"

namespace fleet::generated {
extern const monitor::CompiledSpec kMissionSpec;
}  // namespace fleet::generated
