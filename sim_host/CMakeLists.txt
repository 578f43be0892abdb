# The simulated world and host-side plumbing: candump log format, scenarios, the
# simulator core (time master), trace files, the in-process mission and the apps.
add_library(fleet_candump STATIC candump/candump_format.cpp)
target_include_directories(fleet_candump PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fleet_candump PUBLIC fleet_hal)

find_package(nlohmann_json 3 REQUIRED)
add_library(fleet_sim_core STATIC
    scenario/scenario.cpp
    scenario/scenario_summary.cpp
    scenario/mission_spec.cpp
    scenario/mission_check.cpp
    security/key_file.cpp
    world/world.cpp
    trace/trace_writer.cpp
    trace/monitor_trace.cpp
    lockstep/sim_core.cpp
    inproc/inproc_mission.cpp
    faults/fault_spec.cpp
    faults/fault_injecting_port.cpp)
target_include_directories(fleet_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fleet_sim_core PUBLIC fleet_firmware fleet_candump fleet_hal_loopback fleet_hal_linux
    nlohmann_json::nlohmann_json)
target_compile_options(fleet_sim_core PRIVATE -Wall -Wextra -Wshadow)
target_compile_definitions(fleet_sim_core PUBLIC FLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(fleet_mission_inproc apps/fleet_mission_inproc.cpp)
target_link_libraries(fleet_mission_inproc PRIVATE fleet_sim_core)

# The multi-process mission over SocketCAN: the simulator and one process per node.
add_executable(fleet_sim apps/fleet_sim.cpp)
target_link_libraries(fleet_sim PRIVATE fleet_sim_core fleet_hal_linux)
add_executable(fleet_node apps/fleet_node.cpp)
target_link_libraries(fleet_node PRIVATE fleet_sim_core fleet_hal_linux)
add_executable(fleet_monitor apps/fleet_monitor.cpp)
target_link_libraries(fleet_monitor PRIVATE fleet_sim_core fleet_replay fleet_hal_linux)
# The bus recorder of tools/mission_on_bus: candump -L lines, read in batches.
add_executable(fleet_bus_record apps/fleet_bus_record.cpp)
target_link_libraries(fleet_bus_record PRIVATE fleet_candump)

# Monte Carlo: seeded in-process missions in parallel, the paper's Tables 1 and 2; the
# tables, shard partials and their merge in montecarlo/.
find_package(Threads REQUIRED)
add_library(fleet_montecarlo STATIC montecarlo/mc_tables.cpp montecarlo/mc_partial.cpp)
target_link_libraries(fleet_montecarlo PUBLIC fleet_sim_core Threads::Threads)
target_compile_options(fleet_montecarlo PRIVATE -Wall -Wextra -Wshadow)
add_executable(fleet_monte_carlo apps/fleet_monte_carlo.cpp)
target_link_libraries(fleet_monte_carlo PRIVATE fleet_montecarlo Threads::Threads)

# Offline monitoring of a recorded bus (fleet_monitor --replay).
add_library(fleet_replay STATIC
    replay/bus_log_reader.cpp
    replay/monitor_replay.cpp
    replay/replay_command.cpp)
target_include_directories(fleet_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fleet_replay PUBLIC fleet_sim_core)
target_compile_options(fleet_replay PRIVATE -Wall -Wextra -Wshadow)
