# C++ codecs generated from the DBC at build time (tools/dbc/generate_codecs.py, canmatrix).
set(FLEET_CODEC_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(FLEET_CODEC_HEADERS
    ${FLEET_CODEC_DIR}/fleet_can/codecs.hpp
    ${FLEET_CODEC_DIR}/fleet_can/catalogue.hpp)
add_custom_command(
    OUTPUT ${FLEET_CODEC_HEADERS}
    COMMAND ${FLEET_PYTHON} ${PROJECT_SOURCE_DIR}/tools/dbc/generate_codecs.py ${FLEET_DBC} ${FLEET_CODEC_DIR}
    DEPENDS ${FLEET_DBC} ${PROJECT_SOURCE_DIR}/tools/dbc/generate_codecs.py
    COMMENT "Generating CAN codecs from can_dbc/fleet.dbc"
    VERBATIM)
add_custom_target(fleet_can_codegen DEPENDS ${FLEET_CODEC_HEADERS})

# Firmware codecs (codecs.hpp) and the host catalogue (catalogue.hpp) share one include root.
add_library(fleet_can_codecs INTERFACE)
add_dependencies(fleet_can_codecs fleet_can_codegen)
target_include_directories(fleet_can_codecs INTERFACE ${FLEET_CODEC_DIR})
target_link_libraries(fleet_can_codecs INTERFACE fleet_core fleet_hal)
