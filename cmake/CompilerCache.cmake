# Host and fuzz builds compile through ccache when it is installed (FLEET_CCACHE=OFF to opt
# out, or set your own CMAKE_<LANG>_COMPILER_LAUNCHER). Paths under the source tree are hashed
# relative to it and the working directory is left out of the hash, so a second clone of the
# project in another folder (as CI makes) hits the objects of the first. The cache is ccache's
# own (~/.cache/ccache by default). The cross build does not use it: its stack analysis reads
# the call sites' source files by the paths gcc writes into the -fcallgraph-info files, which
# ccache's relative paths would break (tools/firmware_budget).
include_guard(GLOBAL)
if(CMAKE_CROSSCOMPILING)
    return()
endif()
find_program(FLEET_CCACHE_PROGRAM ccache)
option(FLEET_CCACHE "Compile through ccache when it is installed" ON)
if(FLEET_CCACHE AND FLEET_CCACHE_PROGRAM)
    get_filename_component(_fleet_ccache_base "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
    foreach(_lang C CXX)
        if(NOT CMAKE_${_lang}_COMPILER_LAUNCHER)
            set(CMAKE_${_lang}_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
                CCACHE_BASEDIR=${_fleet_ccache_base} CCACHE_NOHASHDIR=1 ${FLEET_CCACHE_PROGRAM})
        endif()
    endforeach()
endif()
