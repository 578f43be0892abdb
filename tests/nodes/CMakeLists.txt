# Node glue (frames in -> step -> frames out) over the loopback bus.
fleet_add_cpputest(test_uav_node LABEL coverage
    SOURCES test_uav_node.cpp
    LIBS fleet_firmware fleet_hal_loopback fleet_hal_linux)

fleet_add_cpputest(test_ugv_node LABEL planner
    SOURCES test_ugv_node.cpp
    LIBS fleet_firmware fleet_hal_loopback fleet_hal_linux)

# The sorted insertion shared by the UAV's queues, the signal set and the obstacle book.
fleet_add_cpputest(test_sorted_insert LABEL coverage SOURCES test_sorted_insert.cpp LIBS fleet_firmware)

# The monitor node: its handoff-target check (a Safe x* is not checked again until a new one
# comes, at most four checks a tick), its end closed over the end SYNC's repeats, its publishing.
fleet_add_cpputest(test_monitor_node MISSION LABEL monitor
    SOURCES test_monitor_node.cpp
    LIBS fleet_replay)
