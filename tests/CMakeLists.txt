# Test support shared by every test binary: CppUTest main + allocation counter.
# An OBJECT library (linked directly into each test), so the counter's __wrap_malloc & co. are linked into every test
# binary whether or not the test itself calls the counter.
add_library(fleet_test_support OBJECT
    support/test_main.cpp
    support/alloc_counter.cpp)
target_include_directories(fleet_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(fleet_test_support PUBLIC CppUTest::CppUTestExt CppUTest::CppUTest)
# Route every malloc-family call of the test binaries through the counter.
target_link_options(fleet_test_support INTERFACE
    -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=free)

# fleet_add_cpputest(<name> [MISSION] LABEL <capability> SOURCES ... [LIBS ...] [ARGS ...])
# One CppUTest binary, registered with CTest under the capability label (docs/design.md §7),
# run with ARGS (CppUTest's command line, e.g. -xg GROUP to leave a group out).
# MISSION: a test that runs missions: tests/mission's helpers (mission_files.hpp) on its include
# path, FLEET_SCENARIO_DIR (sim_host/scenarios) and FLEET_TEST_OUT_DIR (out/ in its build folder).
function(fleet_add_cpputest name)
    cmake_parse_arguments(ARG "MISSION" "LABEL" "SOURCES;LIBS;ARGS" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE ${ARG_LIBS} fleet_test_support)
    if(ARG_MISSION)
        target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/mission)
        target_compile_definitions(${name} PRIVATE
            FLEET_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sim_host/scenarios"
            FLEET_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/out")
    endif()
    add_test(NAME ${name} COMMAND ${name} ${ARG_ARGS})
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABEL}")
endfunction()

# release_checks: what tools/run_tests builds of host-release, the programs that its
# release-labelled tests run plus the benchmarks (the unit tests run in host-debug, so their
# optimised binaries are not built there). Each such test names what it runs next to it.
add_custom_target(release_checks)
function(fleet_release_test_needs)
    add_dependencies(release_checks ${ARGN})
endfunction()
# The long release tests carry COST, about their seconds when run alone: ctest -j starts the
# longest first (a clean clone has no timing history to order by). So do host-debug's seven
# longest (13-24 s under the sanitizers), which otherwise started last and ran alone at the end.

# Tests that need the optimised build (off in host-debug, see tests/README.md).
option(FLEET_VCAN_TESTS "Register the tests that need a vcan interface" ON)
option(FLEET_SLOW_TESTS "Register the tests that need an optimised build" ON)

add_subdirectory(support)
add_subdirectory(codec)
add_subdirectory(hal)
add_subdirectory(coverage)
add_subdirectory(nodes)
add_subdirectory(qp)
add_subdirectory(planner)
add_subdirectory(guidance)
add_subdirectory(monitor)
add_subdirectory(mission)
add_subdirectory(scenario)
add_subdirectory(reliability)
add_subdirectory(vcan)
add_subdirectory(bus_analysis)
add_subdirectory(timing)
add_subdirectory(stm32f446)
add_subdirectory(qemu)
add_subdirectory(firmware_budget)
add_subdirectory(secoc)
add_subdirectory(replay)
add_subdirectory(pyfleet)
add_subdirectory(layers)
