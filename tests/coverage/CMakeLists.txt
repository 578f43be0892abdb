# Coverage quadrature against an independent brute-force reference (double, every grid
# point, every neighbour). The reference is a library of its own so benchmarks can time
# it next to the firmware.
add_library(fleet_coverage_reference STATIC coverage_reference.cpp)
target_include_directories(fleet_coverage_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fleet_coverage_reference PUBLIC fleet_firmware)
target_compile_options(fleet_coverage_reference PRIVATE -Wall -Wextra -Wconversion -Wshadow)

fleet_add_cpputest(test_coverage_reference LABEL coverage
    SOURCES test_coverage_reference.cpp
    LIBS fleet_coverage_reference fleet_firmware)
target_compile_options(test_coverage_reference PRIVATE -Wall -Wextra -Wshadow)

# The coverage law in closed loop with an in-test integrator: Lyapunov decrease, phi1, phi2.
fleet_add_cpputest(test_coverage_closed_loop LABEL coverage
    SOURCES test_coverage_closed_loop.cpp
    LIBS fleet_firmware)
