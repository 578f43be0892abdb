# Host side of the QEMU replay (README.md): prepare a replay (config + input from a mission's
# bus log) and the host twin that runs the same replay core as the images.
add_executable(fleet_replay_prepare replay_prepare.cpp)
target_link_libraries(fleet_replay_prepare PRIVATE fleet_replay_core fleet_sim_core)
target_compile_options(fleet_replay_prepare PRIVATE -Wall -Wextra -Wshadow)
add_executable(fleet_replay_host replay_host.cpp)
target_link_libraries(fleet_replay_host PRIVATE fleet_replay_core fleet_hal_linux)
target_compile_options(fleet_replay_host PRIVATE -Wall -Wextra -Wshadow)
