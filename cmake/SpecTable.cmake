# fleet_spec_table(<out.cpp> SPEC <file> (SCENARIO <file> | PERIOD_S <T>) [SYMBOL <name>]
#                  [FORMULAS a b ...] [CONSTS n=v ...])
# A custom command that compiles a SaSTL spec into a C++ constant (tools/spec_table): the
# compiled form for a flash image's .rodata. In a cross build the generator is built with
# the host compiler (FLEET_HOST_CXX) from the same parser sources the firmware uses.
include(HostTool)

set(FLEET_SPEC_TABLE_SOURCES
    ${PROJECT_SOURCE_DIR}/tools/spec_table/spec_table.cpp
    ${PROJECT_SOURCE_DIR}/firmware/monitor/spec_parser.cpp
    ${PROJECT_SOURCE_DIR}/firmware/monitor/lexer.cpp
    ${PROJECT_SOURCE_DIR}/firmware/monitor/location.cpp
    ${PROJECT_SOURCE_DIR}/firmware/coverage/coverage_params.cpp
    ${PROJECT_SOURCE_DIR}/firmware/planner/planner_params.cpp
    ${PROJECT_SOURCE_DIR}/sim_host/scenario/scenario.cpp
    ${PROJECT_SOURCE_DIR}/sim_host/scenario/mission_spec.cpp)

function(fleet_spec_table out)
    cmake_parse_arguments(ARG "" "SPEC;PERIOD_S;SCENARIO;SYMBOL" "FORMULAS;CONSTS" ${ARGN})
    file(GLOB_RECURSE headers ${PROJECT_SOURCE_DIR}/firmware/monitor/*.hpp ${PROJECT_SOURCE_DIR}/sim_host/scenario/*.hpp)
    fleet_host_tool(spec_table tool SOURCES ${FLEET_SPEC_TABLE_SOURCES} HEADERS ${headers}
        INCLUDES ${PROJECT_SOURCE_DIR}/firmware ${PROJECT_SOURCE_DIR}/sim_host)
    fleet_host_tool_dependency(spec_table deps)
    set(args --spec ${ARG_SPEC} --out ${out})
    if(ARG_PERIOD_S)
        list(APPEND args --period-s ${ARG_PERIOD_S})
    endif()
    if(ARG_SCENARIO)
        list(APPEND args --scenario ${ARG_SCENARIO})
    endif()
    if(ARG_SYMBOL)
        list(APPEND args --symbol ${ARG_SYMBOL})
    endif()
    if(ARG_FORMULAS)
        list(JOIN ARG_FORMULAS "," formulas)
        list(APPEND args --formulas ${formulas})
    endif()
    foreach(c IN LISTS ARG_CONSTS)
        list(APPEND args --const ${c})
    endforeach()
    add_custom_command(OUTPUT ${out}
        COMMAND ${tool} ${args}
        DEPENDS ${deps} ${ARG_SPEC} ${ARG_SCENARIO}
        COMMENT "Compiling ${ARG_SPEC} into ${out}")
endfunction()
