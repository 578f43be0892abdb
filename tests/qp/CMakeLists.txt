# Dense QP solver (firmware/planner/qp/) against an independent double-precision reference:
# exhaustive active-set enumeration and a scale-aware KKT checker (qp_reference.hpp).
# The reference is compiled optimised even in the debug build (still under the sanitizers),
# because the property test enumerates every active set of thousands of instances.
add_library(fleet_qp_reference STATIC qp_reference.cpp)
target_include_directories(fleet_qp_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(fleet_qp_reference PRIVATE -O2 -Wall -Wextra -Wconversion -Wshadow)

# The batteries run optimised (-Og: as fast here as -O1, which took twice as long to compile them
# under the sanitizers, and with -g1 line tables only: the sanitizers' reports keep file and line;
# their locals were optimised out anyway). These sources were half of host-debug's compile time.
set(fleet_qp_test_options -Og -g1 -Wall -Wextra -Wshadow)

# The reference on its own: hand-solved problems, its KKT residuals, a second method.
fleet_add_cpputest(test_qp_reference LABEL qp
    SOURCES test_qp_reference.cpp
    LIBS fleet_qp_reference fleet_firmware)
target_compile_options(test_qp_reference PRIVATE ${fleet_qp_test_options})

# The solver: >= 10 000 seeded random QPs, degenerate and invalid inputs, warm start,
# allocations, the UGV-shaped problem; and the special case against DenseQp on UGV-shaped
# instances, nearly dependent rows included (test_qp_diagonal.cpp, group QpDiagonal), and its
# box solve against the same bounds as rows (test_qp_box.cpp, group QpDiagonalBox).
fleet_add_cpputest(test_qp LABEL qp
    SOURCES test_qp_random.cpp test_qp_degenerate.cpp test_qp_ugv.cpp test_qp_diagonal.cpp test_qp_box.cpp tested_qp.cpp
    LIBS fleet_qp_reference fleet_firmware
    ARGS -xg QpDiagonal)
target_compile_options(test_qp PRIVATE ${fleet_qp_test_options})
# test_qp: the battery on DenseQp (QpDiagonal and QpDiagonalBox, matched by -xg's substring,
# left out: they run once, below).
set_tests_properties(test_qp PROPERTIES ENVIRONMENT FLEET_QP_TESTED=dense)
# The same binary, the battery on DiagonalQp3 wherever N = 3 (tested_qp.hpp), and QpDiagonal.
add_test(NAME test_qp_diagonal COMMAND test_qp)
set_tests_properties(test_qp_diagonal PROPERTIES LABELS qp ENVIRONMENT FLEET_QP_TESTED=diagonal)
