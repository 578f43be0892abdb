# SecOC primitives: SipHash-2-4 against the reference vectors and an independent
# implementation, the truncated frame MAC and its verification, key files.
fleet_add_cpputest(test_secoc LABEL reliability
    SOURCES test_secoc.cpp ../../sim_host/security/key_file.cpp
    LIBS fleet_firmware)
target_include_directories(test_secoc PRIVATE ${PROJECT_SOURCE_DIR}/sim_host)
# Key files the tests write: under the build tree, never the source tree.
target_compile_definitions(test_secoc PRIVATE FLEET_SECOC_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}")

# The SecOC port decorator (firmware/secoc) over the loopback bus.
fleet_add_cpputest(test_secoc_port LABEL reliability
    SOURCES test_secoc_port.cpp
    LIBS fleet_firmware fleet_hal_loopback)

# SecOC over a whole in-process mission: same outputs on and off, forgeries and replays rejected.
fleet_add_cpputest(test_secoc_mission MISSION LABEL reliability
    SOURCES test_secoc_mission.cpp
    LIBS fleet_sim_core)
