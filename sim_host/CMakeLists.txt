# The simulated world and host-side plumbing. So far: candump log format.
add_library(fleet_candump STATIC candump/candump_format.cpp)
target_include_directories(fleet_candump PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fleet_candump PUBLIC fleet_hal)
