# Portable, allocation-free node code (DESIGN §2). One folder per capability.

# core/: E2E protection (CRC-8, alive counters), codec status and reject counters.
add_library(fleet_core INTERFACE)
target_include_directories(fleet_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fleet_core INTERFACE Eigen3::Eigen fleet_hal)

# monitor/: the SaSTL engine; self-contained (no other firmware folder, no hal).
set(fleet_monitor_sources
    monitor/location.cpp
    monitor/snapshot.cpp
    monitor/spatial_index.cpp
    monitor/lexer.cpp
    monitor/spec_parser.cpp
    monitor/expr_eval.cpp
    monitor/instant_eval.cpp
    monitor/engine.cpp)

# fleet_firmware: the firmware library every image and host build links. Its compile
# rules (fleet_firmware_options) are the ones the Cortex-M4F gate enforces.
add_library(fleet_firmware STATIC
    core/codec_gate.cpp
    secoc/secoc_port.cpp
    coverage/coverage_params.cpp
    coverage/signal_set.cpp
    coverage/neighbours.cpp
    coverage/voronoi_cell.cpp
    coverage/cell_moments.cpp
    coverage/coverage_controller.cpp
    ${fleet_monitor_sources}
    nodes/uav_node.cpp
    nodes/ugv_node.cpp
    guidance/advice_policy.cpp
    guidance/target_check.cpp
    nodes/monitor_node.cpp
    planner/planner_params.cpp
    planner/composite_barrier.cpp
    planner/qp/dense_qp_instances.cpp
    planner/ugv_planner.cpp)
fleet_firmware_options(fleet_firmware)
target_link_libraries(fleet_firmware PUBLIC fleet_core fleet_can_codecs)

# Host only: the same monitor sources with 8192 locations per type (16-bit indices) for
# bench_monitor's n = 10 000 agents and the wide-population test. Never linked together
# with fleet_firmware (one definition of each monitor class per program).
if(NOT CMAKE_CROSSCOMPILING)
    add_library(fleet_monitor_wide STATIC ${fleet_monitor_sources})
    fleet_firmware_options(fleet_monitor_wide)
    target_include_directories(fleet_monitor_wide PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(fleet_monitor_wide PUBLIC FLEET_MONITOR_MAX_PER_TYPE=8192)
endif()
