# tools/timing/timing_report on synthetic record files (a Python script test; nothing to build).
# Outputs: statistics vs an independent reference, misses, budget, icount, trace, figures.
# Clocks: v2 records judged on the clock their mode calls for (CPU time, nothing, wall clock).
# BadInput: truncated, out-of-order, garbage, wrong-header and empty files are reported.
set(FLEET_TIMING_TEST ${CMAKE_CURRENT_SOURCE_DIR}/test_timing_report.py)
set(FLEET_TIMING_TOOL ${PROJECT_SOURCE_DIR}/tools/timing/timing_report)

add_test(NAME timing_report_outputs
    COMMAND ${FLEET_PYTHON} ${FLEET_TIMING_TEST} --tool ${FLEET_TIMING_TOOL}
        --work ${CMAKE_CURRENT_BINARY_DIR}/outputs Outputs)
set_tests_properties(timing_report_outputs PROPERTIES LABELS "mission" TIMEOUT 600 COST 24)

add_test(NAME timing_report_clocks
    COMMAND ${FLEET_PYTHON} ${FLEET_TIMING_TEST} --tool ${FLEET_TIMING_TOOL}
        --work ${CMAKE_CURRENT_BINARY_DIR}/clocks Clocks)
set_tests_properties(timing_report_clocks PROPERTIES LABELS "mission" TIMEOUT 600)

add_test(NAME timing_report_bad_input
    COMMAND ${FLEET_PYTHON} ${FLEET_TIMING_TEST} --tool ${FLEET_TIMING_TOOL}
        --work ${CMAKE_CURRENT_BINARY_DIR}/bad_input BadInput)
set_tests_properties(timing_report_bad_input PROPERTIES LABELS "reliability" TIMEOUT 600)

# NodeLoop's records (wall and thread CPU time) judged by the tool: a clean lockstep run passes,
# a step made to burn 2.5 periods of CPU time (FLEET_TEST_SLOW_STEP) is flagged and named.
fleet_add_cpputest(test_node_loop_timing LABEL mission
    SOURCES test_node_loop_timing.cpp
    LIBS fleet_sim_core fleet_hal_linux)
target_compile_definitions(test_node_loop_timing PRIVATE
    FLEET_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/node_loop"
    FLEET_PYTHON="${FLEET_PYTHON}" FLEET_TIMING_REPORT="${FLEET_TIMING_TOOL}")
set_tests_properties(test_node_loop_timing PROPERTIES TIMEOUT 600)
