# Scenario fields (advice, target policy, noise) and the simulator's seeded noise.
fleet_add_cpputest(test_scenario_fields LABEL mission
    SOURCES test_scenario_fields.cpp
    LIBS fleet_sim_core)
target_compile_definitions(test_scenario_fields PRIVATE
    FLEET_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sim_host/scenarios")

# The JSON Schema of the scenario files (sim_host/scenarios/scenario.schema.json) and the
# loader accept and reject the same files (python3-jsonschema; check_schema_agreement.py).
add_executable(scenario_verdicts scenario_verdicts.cpp)
target_link_libraries(scenario_verdicts PRIVATE fleet_sim_core)
add_test(NAME scenario_schema_agreement
    COMMAND ${FLEET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_schema_agreement.py
        ${PROJECT_SOURCE_DIR}/sim_host/scenarios/scenario.schema.json ${PROJECT_SOURCE_DIR}/sim_host/scenarios
        ${CMAKE_CURRENT_SOURCE_DIR}/test_scenario_fields.cpp $<TARGET_FILE:scenario_verdicts>
        ${CMAKE_CURRENT_BINARY_DIR}/schema_agreement)
set_tests_properties(scenario_schema_agreement PROPERTIES LABELS "mission" TIMEOUT 60)
