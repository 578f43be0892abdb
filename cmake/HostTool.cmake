# fleet_host_tool(<name> <out_var> SOURCES <file>... [INCLUDES <dir>...] [HEADERS <file>...])
# Sets <out_var> to the path of a build-time generator program (tools/<name>). In a host build
# it is the CMake target <name>; in a cross build the same sources are compiled with the host
# compiler (FLEET_HOST_CXX) into host_tools/<name> (custom target fleet_host_<name>), rebuilt
# when a source or one of HEADERS changes.
set(FLEET_HOST_CXX c++ CACHE STRING "Host C++ compiler for build-time tools of cross builds")

function(fleet_host_tool name out_var)
    cmake_parse_arguments(ARG "" "" "SOURCES;INCLUDES;HEADERS" ${ARGN})
    if(NOT CMAKE_CROSSCOMPILING)
        set(${out_var} $<TARGET_FILE:${name}> PARENT_SCOPE)
        return()
    endif()
    set(tool ${PROJECT_BINARY_DIR}/host_tools/${name})
    if(NOT TARGET fleet_host_${name})
        list(TRANSFORM ARG_INCLUDES PREPEND -I OUTPUT_VARIABLE include_flags)
        add_custom_command(OUTPUT ${tool}
            COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/host_tools
            COMMAND ${FLEET_HOST_CXX} -std=c++17 -O1 ${include_flags} ${ARG_SOURCES} -o ${tool}
            DEPENDS ${ARG_SOURCES} ${ARG_HEADERS}
            COMMENT "Building the host tool ${name}")
        add_custom_target(fleet_host_${name} DEPENDS ${tool})
    endif()
    set(${out_var} ${tool} PARENT_SCOPE)
endfunction()

# The file or target a custom command running fleet_host_tool(<name>)'s program depends on.
function(fleet_host_tool_dependency name out_var)
    if(CMAKE_CROSSCOMPILING)
        set(${out_var} ${PROJECT_BINARY_DIR}/host_tools/${name} PARENT_SCOPE)
    else()
        set(${out_var} ${name} PARENT_SCOPE)
    endif()
endfunction()
