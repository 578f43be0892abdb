# Portable, allocation-free node code (docs/design.md §2). One folder per capability, one library per
# folder; each library links only the capabilities it may use (docs/design.md §2).
#
# Sources include as "<capability>/<file>.hpp". So that a capability sees only what it links,
# a library does not export firmware/ as its include root (that would make every folder
# visible): it exports firmware_include/<capability>/ in the build tree, which holds a single
# link <capability> -> firmware/<capability>. An include of a capability that is not linked
# then fails to build ("No such file or directory"). tools/layers/check_layers checks the same
# arrows on the sources, including relative ("../") includes the compiler cannot stop.

# fleet_firmware_capability(<folder> [SOURCES ...] [LINKS ...] [NAME <target>] [DEFINES ...])
# One library for firmware/<folder>: STATIC with sources, INTERFACE without.
function(fleet_firmware_capability folder)
    cmake_parse_arguments(ARG "" "NAME" "SOURCES;LINKS;DEFINES" ${ARGN})
    set(name fleet_${folder})
    if(ARG_NAME)
        set(name ${ARG_NAME})
    endif()
    set(root ${PROJECT_BINARY_DIR}/firmware_include/${folder})
    file(MAKE_DIRECTORY ${root})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
    if(ARG_SOURCES)
        add_library(${name} STATIC ${ARG_SOURCES})
        target_include_directories(${name} PUBLIC ${root})
        target_link_libraries(${name} PUBLIC ${ARG_LINKS})
        target_compile_definitions(${name} PUBLIC ${ARG_DEFINES})
        fleet_firmware_options(${name})
    else()
        add_library(${name} INTERFACE)
        target_include_directories(${name} INTERFACE ${root})
        target_link_libraries(${name} INTERFACE ${ARG_LINKS})
        target_compile_features(${name} INTERFACE cxx_std_17)
    endif()
endfunction()

# core/: E2E (CRC-8, alive counters), inboxes, reject counters, step statistics, SipHash/SecOC,
# TextBuffer. Headers only; -> hal seam (the generated codecs include core, not the reverse).
fleet_firmware_capability(core LINKS fleet_hal)

# secoc/: the SecOC port decorator (authenticated frames) -> core, hal seam, codecs.
fleet_firmware_capability(secoc
    SOURCES secoc/secoc_port.cpp
    LINKS fleet_core fleet_can_codecs fleet_hal)

# coverage/: Voronoi coverage control (eq. 4, 7-9) -> core.
fleet_firmware_capability(coverage
    SOURCES
        coverage/coverage_params.cpp
        coverage/signal_set.cpp
        coverage/neighbours.cpp
        coverage/voronoi_cell.cpp
        coverage/cell_moments.cpp
        coverage/coverage_controller.cpp
    LINKS fleet_core)

# planner/ (with qp/): composite CBF and the QP of (21)-(22) -> nothing but Eigen.
# The *_instances.cpp files instantiate the solvers at every common size: a compile gate (every
# line built for the M4F and, with the warnings as errors, in host-debug), never needed to link
# (each user instantiates what it uses). host-release leaves them out (FLEET_QP_EVERY_SIZE OFF):
# at -O3 they were 27 of the 150 CPU seconds the test command compiles there.
option(FLEET_QP_EVERY_SIZE "Instantiate the QP solvers at every common size (compile gate)" ON)
set(fleet_planner_sources
    planner/planner_params.cpp
    planner/composite_barrier.cpp
    planner/ugv_planner.cpp)
if(FLEET_QP_EVERY_SIZE OR CMAKE_CROSSCOMPILING)
    list(APPEND fleet_planner_sources
        planner/qp/dense_qp_instances.cpp
        planner/qp/diagonal_qp3_instances.cpp)
endif()
fleet_firmware_capability(planner
    SOURCES ${fleet_planner_sources}
    LINKS Eigen3::Eigen)

# monitor/: the SaSTL engine -> core (TextBuffer for diagnostics).
set(fleet_monitor_sources
    monitor/location.cpp
    monitor/snapshot.cpp
    monitor/spatial_index.cpp
    monitor/lexer.cpp
    monitor/spec_parser.cpp
    monitor/expr_eval.cpp
    monitor/instant_eval.cpp
    monitor/instant_pairs.cpp
    monitor/engine.cpp
    monitor/engine_bounds.cpp)
fleet_firmware_capability(monitor NAME fleet_monitor_lib SOURCES ${fleet_monitor_sources} LINKS fleet_core)

# guidance/: robustness -> advice and target check; pure functions, nothing else.
fleet_firmware_capability(guidance
    SOURCES
        guidance/advice_policy.cpp
        guidance/target_check.cpp)

# nodes/: frames in -> step -> frames out; the only folder that uses all of the above.
fleet_firmware_capability(nodes
    SOURCES
        nodes/uav_node.cpp
        nodes/ugv_node.cpp
        nodes/monitor_node.cpp
    LINKS fleet_core fleet_coverage fleet_planner fleet_monitor_lib fleet_guidance
        fleet_can_codecs fleet_hal)

# fleet_firmware: every capability, what images and host programs link. Its own source is
# core/'s codec gate: every generated family through encode/decode/Inbox, so the cross
# build compiles all of them under the firmware rules.
add_library(fleet_firmware STATIC core/codec_gate.cpp)
fleet_firmware_options(fleet_firmware)
target_link_libraries(fleet_firmware PUBLIC fleet_nodes fleet_core fleet_coverage fleet_planner
    fleet_monitor_lib fleet_guidance fleet_secoc fleet_can_codecs)

# Host only: the monitor capability again with 8192 locations per type (16-bit indices) for
# bench_monitor's n = 10 000 agents and the wide-population test. The limit is a compile-time
# constant (limits.hpp), hence a second build of the same sources. Never linked together with
# fleet_firmware (one definition of each monitor class per program).
if(NOT CMAKE_CROSSCOMPILING)
    fleet_firmware_capability(monitor NAME fleet_monitor_wide SOURCES ${fleet_monitor_sources}
        LINKS fleet_core DEFINES FLEET_MONITOR_MAX_PER_TYPE=8192)
endif()
