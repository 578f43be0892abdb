# In-process CAN bus and simulated clock: deterministic tests and fast lockstep runs.
# Written to firmware rules (no allocation after construction, no exceptions).
# RTTI stays on: host test binaries built with UBSan's vptr check need the
# typeinfo of these polymorphic classes.
add_library(fleet_hal_loopback STATIC
    src/sim_clock.cpp
    src/loopback_bus.cpp
    src/loopback_port.cpp
    src/fault_model.cpp)
target_include_directories(fleet_hal_loopback PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fleet_hal_loopback PUBLIC fleet_hal)
target_compile_options(fleet_hal_loopback PRIVATE
    -Wall -Wextra -Wconversion -Wsign-conversion -Wdouble-promotion -Wshadow -Werror
    $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions>)
