# node_config_table: a scenario's node configurations as a C++ header (flash images).
add_executable(node_config_table node_config_table.cpp)
target_link_libraries(node_config_table PRIVATE fleet_sim_core)
target_compile_options(node_config_table PRIVATE -Wall -Wextra -Wshadow)
