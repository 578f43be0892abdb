# The seam between firmware and the world. Interfaces are portable (header-only);
# implementations depend on an OS or a chip.
add_library(fleet_hal INTERFACE)
target_include_directories(fleet_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(fleet_hal INTERFACE cxx_std_17)

if(NOT CMAKE_CROSSCOMPILING)
    add_subdirectory(loopback)
    add_subdirectory(linux)
endif()
