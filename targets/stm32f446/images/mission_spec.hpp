#pragma once
// The monitor image's compiled spec: specs/phi.sastl with the scenario's constants,
// restricted to FLEET_STM32F446_MONITOR_FORMULAS, generated at build time by tools/spec_table
// (mission_spec_table.cpp in the build tree). In flash.
#include <cstdint>

#include "monitor/compiled_spec.hpp"

namespace fleet::generated {
extern const monitor::CompiledSpec kMissionSpec;
}  // namespace fleet::generated

namespace fleet::image {
/// Engine cells of the monitor image (CMake FLEET_STM32F446_MONITOR_CELLS); the spec with this
/// scenario's population needs Engine::cells_required() of them (checked by the image test).
constexpr std::uint32_t kMonitorCells = FLEET_IMAGE_MONITOR_CELLS;
}  // namespace fleet::image
