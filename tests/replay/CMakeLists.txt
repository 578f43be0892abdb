# Offline monitoring of a recorded bus (sim_host/replay/, fleet_monitor --replay).
fleet_add_cpputest(test_monitor_replay MISSION LABEL monitor
    SOURCES test_monitor_replay.cpp test_bus_log_reader.cpp
    LIBS fleet_replay)
# The paper's default mission (2002 ticks, 40 vehicles): optimised build only.
if(FLEET_SLOW_TESTS)
    fleet_add_cpputest(test_monitor_replay_paper MISSION LABEL monitor
        SOURCES test_monitor_replay_paper.cpp
        LIBS fleet_replay)
endif()

# canplayer plays a recorded mission into vcan0, the live fleet_monitor evaluates it: the same
# rows as the offline replay of that log.
if(FLEET_VCAN_TESTS)
    add_test(NAME monitor_replay_canplayer_vcan
        COMMAND ${PROJECT_SOURCE_DIR}/tools/vcan --
            ${CMAKE_CURRENT_SOURCE_DIR}/run_canplayer_replay.sh $<TARGET_FILE_DIR:fleet_monitor>
            ${PROJECT_SOURCE_DIR}/sim_host/scenarios/ci_small.json ${CMAKE_CURRENT_BINARY_DIR}/canplayer)
    set_tests_properties(monitor_replay_canplayer_vcan PROPERTIES LABELS "monitor;vcan;release" TIMEOUT 900 COST 35)
endif()
