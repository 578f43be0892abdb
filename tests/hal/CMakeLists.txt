# HAL implementations: loopback bus semantics (priority, filters, bit timing,
# determinism, no allocation) and the Linux clocks/SocketCAN error paths.
fleet_add_cpputest(test_hal_loopback LABEL hal
    SOURCES
        test_sim_clock.cpp
        test_loopback_delivery.cpp
        test_loopback_timing.cpp
        test_loopback_determinism.cpp
    LIBS fleet_hal_loopback)

# Runs without CAN in the kernel; the live-bus tests are in tests/vcan.
fleet_add_cpputest(test_hal_linux LABEL hal
    SOURCES
        test_posix_clock.cpp
        test_tsc_clock.cpp
        test_socketcan_error.cpp
        test_socketcan_filter.cpp
        test_socketcan_port.cpp
    LIBS fleet_hal_linux)
