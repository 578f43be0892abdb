# Whole missions: in one process over the loopback bus (here), and over a real vcan with
# one process per node (run_vcan_mission.sh, from the host-release build).
fleet_add_cpputest(test_mission_inproc MISSION LABEL mission
    SOURCES test_mission_inproc.cpp
    LIBS fleet_sim_core)

# The monitor node over a recorded mission: zero allocations from first frame to report.
fleet_add_cpputest(test_monitor_node_allocation MISSION LABEL monitor
    SOURCES test_monitor_node_allocation.cpp
    LIBS fleet_sim_core)

if(FLEET_VCAN_TESTS)
    # tools/mission_on_bus and the scripts of tests/reliability, replay and pyfleet run these.
    fleet_release_test_needs(fleet_sim fleet_node fleet_monitor fleet_bus_record fleet_mission_inproc)
    foreach(check determinism node-killed)
        add_test(NAME mission_vcan_${check}
            COMMAND ${PROJECT_SOURCE_DIR}/tools/vcan --
                ${CMAKE_CURRENT_SOURCE_DIR}/run_vcan_mission.sh ${check} $<TARGET_FILE_DIR:fleet_sim>
                ${PROJECT_SOURCE_DIR}/sim_host/scenarios/ci_small.json ${CMAKE_CURRENT_BINARY_DIR}/vcan_${check})
        set_tests_properties(mission_vcan_${check} PROPERTIES LABELS "mission;vcan;release" TIMEOUT 900 COST 45)
    endforeach()
endif()

# The 100-run Monte Carlo of Tables 1 and 2 (optimised build only: minutes under ASan):
# tables complete, then held to check_table2_floors.py's floors (the monitor's advice must
# beat the baseline, Table 2; every formula nearly always holds, Table 1).
if(FLEET_SLOW_TESTS)
    fleet_release_test_needs(fleet_monte_carlo)
    add_test(NAME mission_monte_carlo_tables
        COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_monte_carlo.sh $<TARGET_FILE:fleet_monte_carlo>
            ${CMAKE_CURRENT_BINARY_DIR}/monte_carlo 100 ${FLEET_PYTHON})
    set_tests_properties(mission_monte_carlo_tables PROPERTIES LABELS "mission;release" TIMEOUT 900 COST 55)
endif()

# Shards and merge: a partial merged alone and 4 shards merged give the single run's files
# byte for byte; gaps, overlaps, other configurations, edited or truncated partials refused.
# A few runs of the small scenario (about 20 s on 2 cores, minutes under ASan).
add_test(NAME mission_monte_carlo_shards
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_monte_carlo_shards.sh $<TARGET_FILE:fleet_monte_carlo>
        ${PROJECT_SOURCE_DIR}/sim_host/scenarios/ci_small.json ${CMAKE_CURRENT_BINARY_DIR}/monte_carlo_shards)
set_tests_properties(mission_monte_carlo_shards PROPERTIES LABELS "mission" TIMEOUT 900 COST 13)

# The cluster recipes are shell around the program the test above checks: optimised build
# only (release label), where they take about 20 s and 40 s.
if(FLEET_SLOW_TESTS)
# The GNU parallel recipe (tools/cluster/mc_parallel) locally, 4 shards 2 at a time: merged
# files equal one run's. Skipped (77) without GNU parallel.
add_test(NAME mission_monte_carlo_parallel
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_mc_parallel.sh $<TARGET_FILE:fleet_monte_carlo>
        ${PROJECT_SOURCE_DIR}/sim_host/scenarios/ci_small.json ${CMAKE_CURRENT_BINARY_DIR}/monte_carlo_parallel)
set_tests_properties(mission_monte_carlo_parallel PROPERTIES LABELS "mission;release" TIMEOUT 300
    SKIP_RETURN_CODE 77)

# The Slurm recipe (tools/cluster/mc_slurm) on a single-node Slurm the test starts itself
# (munged, slurmctld, slurmd from its build folder): sbatch --test-only, an array of 4 shards
# and the merge job equal one run's files; a failing shard cancels the merge. About 40 s.
# Skipped (77, reason printed) without root or slurm-wlm/munge, or if the daemons do not start.
add_test(NAME mission_monte_carlo_slurm
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_mc_slurm.sh $<TARGET_FILE:fleet_monte_carlo>
        ${PROJECT_SOURCE_DIR}/sim_host/scenarios/ci_small.json ${CMAKE_CURRENT_BINARY_DIR}/monte_carlo_slurm)
set_tests_properties(mission_monte_carlo_slurm PROPERTIES LABELS "mission;release" TIMEOUT 300
    SKIP_RETURN_CODE 77)
endif()

# The floors checker itself, on hand-written tables (fixtures/): passes on its floors, misses
# each floor it should. A Python script test; nothing to build.
add_test(NAME mission_monte_carlo_floors_checker
    COMMAND ${FLEET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_check_table2_floors.py
        ${CMAKE_CURRENT_SOURCE_DIR}/check_table2_floors.py ${CMAKE_CURRENT_SOURCE_DIR}/fixtures
        ${CMAKE_CURRENT_BINARY_DIR}/floors_checker)
set_tests_properties(mission_monte_carlo_floors_checker PROPERTIES LABELS "mission" TIMEOUT 60)

# Monitored mode: the advice follows the spec's phi3 (the engine), corrected targets are clear.
fleet_add_cpputest(test_advice_from_engine MISSION LABEL mission
    SOURCES test_advice_from_engine.cpp
    LIBS fleet_sim_core)
set_tests_properties(test_advice_from_engine PROPERTIES COST 22)

# tools/plots over a synthetic mission: every figure drawn, summary.md complete, bad inputs refused.
add_test(NAME mission_figures_synthetic COMMAND ${PROJECT_SOURCE_DIR}/tools/plots/test_mission_figures.sh)
set_tests_properties(mission_figures_synthetic PROPERTIES LABELS "mission" TIMEOUT 300 COST 24)
