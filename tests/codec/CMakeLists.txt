fleet_add_cpputest(test_codec LABEL codec
    SOURCES test_e2e.cpp test_codecs.cpp test_codec_garbage.cpp test_inbox.cpp test_can_plan.cpp
    LIBS fleet_core fleet_can_codecs fleet_nodes)
# test_can_plan reads the DBC's own text (value tables, transmitters, receivers).
target_compile_definitions(test_codec PRIVATE FLEET_DBC_PATH="${FLEET_DBC}")

# Independent check: frames the C++ encoder writes decode with canmatrix (Debian's)
# to the same physical values, and their CRCs match a Python CRC-8.
add_executable(codec_vectors codec_vectors.cpp)
target_link_libraries(codec_vectors PRIVATE fleet_can_codecs fleet_candump)
add_test(NAME codec_canmatrix_agreement
    COMMAND ${CMAKE_COMMAND} -E env
        ${FLEET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_with_canmatrix.py
        --dbc ${FLEET_DBC} --vectors $<TARGET_FILE:codec_vectors> --workdir ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(codec_canmatrix_agreement PROPERTIES LABELS codec)

# The committed DBC must be exactly what the CAN plan generates.
add_test(NAME dbc_matches_plan
    COMMAND ${FLEET_PYTHON} ${PROJECT_SOURCE_DIR}/tools/dbc/generate_dbc.py --check ${FLEET_DBC})
set_tests_properties(dbc_matches_plan PROPERTIES LABELS codec)

# Exact float -> integer rounding of every encoded field (core/rounding.hpp) against std::round.
fleet_add_cpputest(test_rounding LABEL codec SOURCES test_rounding.cpp LIBS fleet_core)
