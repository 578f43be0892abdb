# CAN bus load and worst-case response times (tools/bus_analysis), label codec.
# Response-time analysis == discrete-event simulation of CAN arbitration on random message sets,
# plus hand-computed examples.
add_test(NAME bus_rta_vs_simulation
    COMMAND ${FLEET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_rta_vs_sim.py)
# The bus_report command: tiny DBC by hand, the real fleet.dbc within budget, exit codes, bad inputs.
add_test(NAME bus_report
    COMMAND ${FLEET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_bus_report.py)
set_tests_properties(bus_rta_vs_simulation bus_report PROPERTIES LABELS codec)
set_tests_properties(bus_report PROPERTIES COST 24)
