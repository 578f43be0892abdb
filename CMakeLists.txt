cmake_minimum_required(VERSION 3.25)
project(uav_ugv_fleet VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

# Debian's interpreter: the only one that sees python3-canmatrix & co.
set(FLEET_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with Debian's canmatrix")
set(FLEET_DBC ${CMAKE_CURRENT_SOURCE_DIR}/can_dbc/fleet.dbc)

include(CompilerCache)
include(FirmwareOptions)
include(SpecTable)
include(NodeConfigTable)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(can_dbc)   # generated codecs (fleet::can)
add_subdirectory(hal)       # seams; host implementations when not cross-compiling
add_subdirectory(firmware)  # portable, allocation-free node code
add_subdirectory(targets)   # images: firmware on a board (image configs on the host too)

if(NOT CMAKE_CROSSCOMPILING)
    enable_testing()
    find_package(CppUTest REQUIRED)
    add_subdirectory(sim_host)
    add_subdirectory(tests)
    add_subdirectory(tools/bench)
    add_subdirectory(tools/spec_table)
    add_subdirectory(tools/node_config_table)
    add_subdirectory(tools/qemu_replay)
endif()
