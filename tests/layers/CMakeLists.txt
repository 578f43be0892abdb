# Layer rules (docs/design.md §2) on the sources: the include graph of firmware/, hal/,
# targets/, sim_host/ and tools/ against tools/layers/rules.json, and the checker itself on
# copies of the tree with upward includes injected (each must be caught).
add_test(NAME layers_include_graph
    COMMAND ${FLEET_PYTHON} ${PROJECT_SOURCE_DIR}/tools/layers/check_layers --root ${PROJECT_SOURCE_DIR})
add_test(NAME layers_checker_catches
    COMMAND ${FLEET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_check_layers.py
        --root ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(layers_include_graph layers_checker_catches PROPERTIES LABELS layers)
