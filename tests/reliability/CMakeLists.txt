# Reliability: freshness and sender checks, forged and replayed frames over a whole mission.
fleet_add_cpputest(test_sync_gate LABEL reliability SOURCES test_sync_gate.cpp LIBS fleet_firmware)
fleet_add_cpputest(test_forged_frames MISSION LABEL reliability
    SOURCES test_forged_frames.cpp
    LIBS fleet_sim_core)
fleet_add_cpputest(test_nan_robustness LABEL reliability SOURCES test_nan_robustness.cpp LIBS fleet_firmware)

# Ctrl-C at random moments of a vcan run (inside User-Mode Linux where the kernel lacks vcan):
# every output complete each time. Three runs in CI; RUNS=20 for the full check.
if(FLEET_VCAN_TESTS)
    add_test(NAME reliability_vcan_sigint
        COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_sigint.sh $<TARGET_FILE_DIR:fleet_sim>
            ${PROJECT_SOURCE_DIR}/sim_host/scenarios/ci_small.json ${CMAKE_CURRENT_BINARY_DIR}/sigint 3 7)
    set_tests_properties(reliability_vcan_sigint PROPERTIES LABELS "reliability;vcan;release" TIMEOUT 900 COST 35)
endif()
fleet_add_cpputest(test_lossy_bus MISSION LABEL reliability SOURCES test_lossy_bus.cpp LIBS fleet_sim_core)
fleet_add_cpputest(test_sync_silence LABEL reliability SOURCES test_sync_silence.cpp LIBS fleet_firmware)
fleet_add_cpputest(test_fault_port LABEL reliability SOURCES test_fault_port.cpp LIBS fleet_sim_core)
fleet_add_cpputest(test_sequence_gaps LABEL reliability SOURCES test_sequence_gaps.cpp LIBS fleet_sim_core)

# Faults over vcan: every process injects seeded loss, corruption, duplication, delay and
# reordering into what it receives; UAV 1 killed and restarted by its supervisor.
if(FLEET_VCAN_TESTS)
    add_test(NAME reliability_vcan_faults
        COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_vcan_faults.sh $<TARGET_FILE_DIR:fleet_sim>
            ${PROJECT_SOURCE_DIR}/sim_host/scenarios/ci_small.json ${CMAKE_CURRENT_BINARY_DIR}/vcan_faults)
    set_tests_properties(reliability_vcan_faults PROPERTIES LABELS "reliability;vcan;release" TIMEOUT 900 COST 95)
endif()
fleet_add_cpputest(test_fault_accounting LABEL reliability SOURCES test_fault_accounting.cpp LIBS fleet_sim_core)
target_compile_definitions(test_fault_accounting PRIVATE FLEET_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sim_host/scenarios")
