# tools/pyfleet (python-can + canmatrix): the module without a bus (label codec), and a whole
# mission over a real vcan with the listener and one UGV driven by the Python node (release).
add_test(NAME pyfleet_module
    COMMAND ${FLEET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_pyfleet.py)
set_tests_properties(pyfleet_module PROPERTIES LABELS codec TIMEOUT 300)

if(FLEET_VCAN_TESTS)
    add_test(NAME pyfleet_vcan_mission
        COMMAND ${PROJECT_SOURCE_DIR}/tools/vcan --
            ${CMAKE_CURRENT_SOURCE_DIR}/run_pyfleet_mission.sh $<TARGET_FILE_DIR:fleet_sim>
            ${PROJECT_SOURCE_DIR}/sim_host/scenarios/ci_small.json ${CMAKE_CURRENT_BINARY_DIR}/vcan_mission 1)
    set_tests_properties(pyfleet_vcan_mission PROPERTIES LABELS "mission;vcan;release" TIMEOUT 1800 COST 60)
endif()
