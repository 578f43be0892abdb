# Scenario fields (advice, target policy, noise) and the simulator's seeded noise.
fleet_add_cpputest(test_scenario_fields LABEL mission
    SOURCES test_scenario_fields.cpp
    LIBS fleet_sim_core)
target_compile_definitions(test_scenario_fields PRIVATE
    FLEET_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sim_host/scenarios")
