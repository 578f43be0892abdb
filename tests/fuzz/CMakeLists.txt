# libFuzzer targets (see README.md). Standalone project, not part of the main build:
#   cmake -S tests/fuzz -B build/fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14
cmake_minimum_required(VERSION 3.25)
project(fleet_fuzz LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g")

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "libFuzzer needs clang (-DCMAKE_CXX_COMPILER=clang++-14)")
endif()

get_filename_component(FLEET_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
include(${FLEET_ROOT}/cmake/CompilerCache.cmake)
set(FLEET_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with Debian's canmatrix")
set(FLEET_DBC ${FLEET_ROOT}/can_dbc/fleet.dbc)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)

# Sanitizers everywhere; any UBSan report aborts (a crash for libFuzzer).
set(FUZZ_SAN -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_compile_options(${FUZZ_SAN} -fsanitize=fuzzer-no-link)
add_link_options(${FUZZ_SAN})

# Codecs: the same generator rule as can_dbc/CMakeLists.txt.
set(FLEET_CODEC_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
include(${FLEET_ROOT}/cmake/FleetCodegen.cmake)
fleet_generate_codecs(fuzz_codegen ${FLEET_ROOT} ${FLEET_PYTHON} ${FLEET_DBC} ${FLEET_CODEC_DIR})

add_library(fuzz_headers INTERFACE)
add_dependencies(fuzz_headers fuzz_codegen)
target_include_directories(fuzz_headers INTERFACE
    ${FLEET_CODEC_DIR} ${FLEET_ROOT}/firmware ${FLEET_ROOT}/hal/include ${FLEET_ROOT}/hal/loopback/include
    ${FLEET_ROOT}/sim_host)
target_compile_definitions(fuzz_headers INTERFACE EIGEN_NO_MALLOC)
target_link_libraries(fuzz_headers INTERFACE Eigen3::Eigen)

# Every firmware source (what fleet_firmware compiles), under its own no-exceptions rule;
# RTTI stays on for UBSan's vptr check. The QP solvers' every-size instantiations are a compile
# gate, not code a target runs (firmware/CMakeLists.txt): under the fuzzer's instrumentation they
# were 45 of the build's 120 CPU seconds.
file(GLOB_RECURSE fuzz_firmware_sources CONFIGURE_DEPENDS ${FLEET_ROOT}/firmware/*.cpp)
list(FILTER fuzz_firmware_sources EXCLUDE REGEX "/planner/qp/[a-z0-9_]+_instances\\.cpp$")
add_library(fuzz_firmware STATIC ${fuzz_firmware_sources})
target_link_libraries(fuzz_firmware PUBLIC fuzz_headers)
target_compile_options(fuzz_firmware PRIVATE -fno-exceptions -fno-math-errno)

add_library(fuzz_loopback STATIC
    ${FLEET_ROOT}/hal/loopback/src/sim_clock.cpp
    ${FLEET_ROOT}/hal/loopback/src/loopback_bus.cpp
    ${FLEET_ROOT}/hal/loopback/src/loopback_port.cpp
    ${FLEET_ROOT}/hal/loopback/src/fault_model.cpp)
target_link_libraries(fuzz_loopback PUBLIC fuzz_headers)
target_compile_options(fuzz_loopback PRIVATE -fno-exceptions)

add_library(fuzz_scenario_lib STATIC
    ${FLEET_ROOT}/sim_host/scenario/scenario.cpp
    ${FLEET_ROOT}/sim_host/scenario/mission_spec.cpp)
target_link_libraries(fuzz_scenario_lib PUBLIC fuzz_firmware nlohmann_json::nlohmann_json)

add_library(fuzz_candump_lib STATIC ${FLEET_ROOT}/sim_host/candump/candump_format.cpp)
target_link_libraries(fuzz_candump_lib PUBLIC fuzz_headers)

# Known findings (crashes/README.md) are tolerated so campaigns look for new ones;
# FUZZ_STRICT=ON makes them failures again (tools/fuzz --replay uses it).
option(FUZZ_STRICT "fail on the known findings of crashes/README.md too" OFF)
if(FUZZ_STRICT)
    add_compile_definitions(FUZZ_STRICT)
endif()

set(FUZZ_TARGETS fuzz_spec fuzz_decoders fuzz_nodes fuzz_scenario fuzz_candump)
foreach(t ${FUZZ_TARGETS})
    add_executable(${t} ${t}.cpp)
    target_link_options(${t} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(${t} PRIVATE FLEET_SOURCE_DIR="${FLEET_ROOT}")
endforeach()
target_link_libraries(fuzz_spec PRIVATE fuzz_firmware)
target_link_libraries(fuzz_decoders PRIVATE fuzz_firmware)
target_link_libraries(fuzz_nodes PRIVATE fuzz_scenario_lib fuzz_loopback)
target_compile_definitions(fuzz_nodes PRIVATE
    FUZZ_SCENARIO_PATH="${FLEET_ROOT}/sim_host/scenarios/ci_small.json"
    FUZZ_SPEC_PATH="${FLEET_ROOT}/specs/phi.sastl")
target_link_libraries(fuzz_scenario PRIVATE fuzz_scenario_lib)
target_compile_definitions(fuzz_scenario PRIVATE FUZZ_SPEC_PATH="${FLEET_ROOT}/specs/phi.sastl")
target_link_libraries(fuzz_candump PRIVATE fuzz_candump_lib)
