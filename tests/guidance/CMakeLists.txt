# Monitor guidance (firmware/guidance): advice policy and target check against in-test references.
fleet_add_cpputest(test_guidance LABEL planner
    SOURCES test_advice_policy.cpp test_target_check.cpp
    LIBS fleet_firmware)

# Engine::members() (firmware/monitor/engine.hpp): per-member values of the outermost binder.
fleet_add_cpputest(test_monitor_members LABEL monitor
    SOURCES test_members.cpp
    LIBS fleet_firmware)
