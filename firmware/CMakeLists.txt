# Portable, allocation-free node code (DESIGN §2). One folder per capability.

# core/: E2E protection (CRC-8, alive counters), codec status and reject counters.
add_library(fleet_core INTERFACE)
target_include_directories(fleet_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fleet_core INTERFACE Eigen3::Eigen fleet_hal)

# fleet_firmware: the firmware library every image and host build links. Its compile
# rules (fleet_firmware_options) are the ones the Cortex-M4F gate enforces.
add_library(fleet_firmware STATIC
    core/codec_gate.cpp
    coverage/coverage_params.cpp
    coverage/signal_set.cpp
    coverage/neighbours.cpp
    coverage/voronoi_cell.cpp
    coverage/cell_moments.cpp
    coverage/coverage_controller.cpp
    monitor/location.cpp
    monitor/snapshot.cpp
    monitor/spatial_index.cpp
    monitor/lexer.cpp
    monitor/spec_parser.cpp
    monitor/expr_eval.cpp
    monitor/instant_eval.cpp
    monitor/engine.cpp
    nodes/uav_node.cpp
    nodes/ugv_node.cpp
    nodes/monitor_node.cpp
    planner/planner_params.cpp
    planner/composite_barrier.cpp
    planner/qp/dense_qp_instances.cpp
    planner/ugv_planner.cpp)
fleet_firmware_options(fleet_firmware)
target_link_libraries(fleet_firmware PUBLIC fleet_core fleet_can_codecs)
