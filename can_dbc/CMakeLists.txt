# C++ codecs generated from the DBC at build time (tools/dbc/generate_codecs.py, canmatrix).
set(FLEET_CODEC_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
include(${PROJECT_SOURCE_DIR}/cmake/FleetCodegen.cmake)
fleet_generate_codecs(fleet_can_codegen ${PROJECT_SOURCE_DIR} ${FLEET_PYTHON} ${FLEET_DBC} ${FLEET_CODEC_DIR})

# Firmware codecs (codecs.hpp) and the host catalogue (catalogue.hpp) share one include root.
add_library(fleet_can_codecs INTERFACE)
add_dependencies(fleet_can_codecs fleet_can_codegen)
target_include_directories(fleet_can_codecs INTERFACE ${FLEET_CODEC_DIR})
target_link_libraries(fleet_can_codecs INTERFACE fleet_core fleet_hal)
