# Linux implementations of the HAL seams: CLOCK_MONOTONIC clock (and its counter-read form
# for hosts where clock_gettime is a system call) and SocketCAN port.
add_library(fleet_hal_linux STATIC
    src/posix_clock.cpp
    src/tsc_clock.cpp
    src/socketcan_error.cpp
    src/socketcan_filter.cpp
    src/socketcan_port.cpp)
target_include_directories(fleet_hal_linux PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fleet_hal_linux PUBLIC fleet_hal)
target_compile_options(fleet_hal_linux PRIVATE
    -Wall -Wextra -Wconversion -Wsign-conversion -Wshadow -Werror
    $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions>)
