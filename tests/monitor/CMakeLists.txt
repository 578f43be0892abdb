# SaSTL monitor (firmware/monitor): the online engine against an independent offline
# reference, parser diagnostics, spatial index and sliding windows against brute force,
# phi1..phi4 of specs/ over synthetic missions, allocations per sample.

# The reference evaluator: its own parser and plain recursion in double (README §1).
add_library(fleet_monitor_reference STATIC
    reference/ref_parser.cpp
    reference/ref_eval.cpp)
target_include_directories(fleet_monitor_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/reference)
target_compile_options(fleet_monitor_reference PRIVATE -Wall -Wextra -Wshadow)

# Trace/formula generators and the engine harness shared by the tests.
add_library(fleet_monitor_testkit STATIC
    harness.cpp
    generators.cpp
    mission.cpp
    scaled_world.cpp)
# sim_host: its whole-file reader (io/read_file.hpp) for the spec files.
target_include_directories(fleet_monitor_testkit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/sim_host)
target_link_libraries(fleet_monitor_testkit PUBLIC fleet_firmware fleet_monitor_reference)
target_compile_options(fleet_monitor_testkit PRIVATE -Wall -Wextra -Wshadow)
target_compile_definitions(fleet_monitor_testkit PUBLIC FLEET_SPECS_DIR="${PROJECT_SOURCE_DIR}/specs")

foreach(name parser semantics windows agreement missions verdicts allocation batch_eval fast_paths)
    fleet_add_cpputest(test_monitor_${name} LABEL monitor
        SOURCES test_${name}.cpp
        LIBS fleet_monitor_testkit)
endforeach()

# The same testkit over the host-only 8192-per-type monitor (bench_monitor uses it too).
add_library(fleet_monitor_testkit_wide STATIC
    harness.cpp
    generators.cpp
    mission.cpp
    scaled_world.cpp)
target_include_directories(fleet_monitor_testkit_wide PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
    ${PROJECT_SOURCE_DIR}/sim_host)
target_link_libraries(fleet_monitor_testkit_wide PUBLIC fleet_monitor_wide fleet_monitor_reference)
target_compile_options(fleet_monitor_testkit_wide PRIVATE -Wall -Wextra -Wshadow)
target_compile_definitions(fleet_monitor_testkit_wide PUBLIC FLEET_SPECS_DIR="${PROJECT_SOURCE_DIR}/specs")

fleet_add_cpputest(test_monitor_wide_population LABEL monitor
    SOURCES test_wide_population.cpp
    LIBS fleet_monitor_testkit_wide)
# The batched paths once more in the wide build: 32-wide batches over full-width columns.
fleet_add_cpputest(test_monitor_batch_eval_wide LABEL monitor
    SOURCES test_batch_eval.cpp
    LIBS fleet_monitor_testkit_wide)
# The fast paths against the general ones at the wide build's batch width and capacities.
fleet_add_cpputest(test_monitor_fast_paths_wide LABEL monitor
    SOURCES test_fast_paths.cpp
    LIBS fleet_monitor_testkit_wide)
set_tests_properties(test_monitor_fast_paths_wide PROPERTIES COST 18)

# tools/spec_table's C++ constant equals the run-time load (what the flash images embed).
foreach(variant All Subset)
    set(args SPEC ${PROJECT_SOURCE_DIR}/specs/phi.sastl PERIOD_S 0.1 SYMBOL kSpecTable${variant}
        CONSTS t_c=60 t_f=110 r_s=40)
    if(variant STREQUAL Subset)
        list(APPEND args FORMULAS phi1 phi3 ugv_separation)
    endif()
    fleet_spec_table(${CMAKE_CURRENT_BINARY_DIR}/spec_table_${variant}.cpp ${args})
endforeach()
fleet_add_cpputest(test_monitor_spec_table LABEL monitor
    SOURCES test_spec_table.cpp ${CMAKE_CURRENT_BINARY_DIR}/spec_table_All.cpp
        ${CMAKE_CURRENT_BINARY_DIR}/spec_table_Subset.cpp
    LIBS fleet_firmware)
target_include_directories(test_monitor_spec_table PRIVATE ${PROJECT_SOURCE_DIR}/sim_host)
target_compile_definitions(test_monitor_spec_table PRIVATE FLEET_SPECS_DIR="${PROJECT_SOURCE_DIR}/specs")
