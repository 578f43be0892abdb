# UGV planner: closed loop with an in-test integrator, and every kind of bad input.
fleet_add_cpputest(test_planner LABEL planner
    SOURCES test_planner_closed_loop.cpp test_planner_inputs.cpp
    LIBS fleet_firmware)
