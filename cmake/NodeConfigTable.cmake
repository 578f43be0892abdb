# fleet_node_config_table(<out.hpp> SCENARIO <file>)
# A custom command that writes a scenario's node configurations as a C++ header for the flash
# images (tools/node_config_table): the values sim_host/apps/node_params.hpp gives for the
# file, so the images carry no second mapping. In a cross build the generator is built with
# the host compiler (FLEET_HOST_CXX) from the host's scenario reader and the firmware headers.
include(HostTool)

set(FLEET_NODE_CONFIG_TABLE_SOURCES
    ${PROJECT_SOURCE_DIR}/tools/node_config_table/node_config_table.cpp
    ${PROJECT_SOURCE_DIR}/firmware/coverage/coverage_params.cpp
    ${PROJECT_SOURCE_DIR}/firmware/planner/planner_params.cpp
    ${PROJECT_SOURCE_DIR}/sim_host/scenario/scenario.cpp)

function(fleet_node_config_table out)
    cmake_parse_arguments(ARG "" "SCENARIO" "" ${ARGN})
    # The node headers see the generated codecs and Eigen (the planner's types).
    get_target_property(codec_includes fleet_can_codecs INTERFACE_INCLUDE_DIRECTORIES)
    get_target_property(eigen_includes Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
    # The mapping and the config structs it fills: a change rebuilds the tool and the header.
    file(GLOB_RECURSE headers ${PROJECT_SOURCE_DIR}/firmware/*.hpp ${PROJECT_SOURCE_DIR}/sim_host/scenario/*.hpp)
    list(APPEND headers ${PROJECT_SOURCE_DIR}/sim_host/apps/node_params.hpp)
    fleet_host_tool(node_config_table tool SOURCES ${FLEET_NODE_CONFIG_TABLE_SOURCES} HEADERS ${headers}
        INCLUDES ${PROJECT_SOURCE_DIR}/firmware ${PROJECT_SOURCE_DIR}/sim_host ${PROJECT_SOURCE_DIR}/hal/include
            ${codec_includes} ${eigen_includes})
    fleet_host_tool_dependency(node_config_table deps)
    get_filename_component(out_dir ${out} DIRECTORY)
    add_custom_command(OUTPUT ${out}
        COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
        COMMAND ${tool} --scenario ${ARG_SCENARIO} --out ${out}
        DEPENDS ${deps} ${ARG_SCENARIO}
        COMMENT "Writing the node configurations of ${ARG_SCENARIO} into ${out}")
endfunction()
