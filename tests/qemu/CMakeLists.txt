# Target tests (label target): the node code on QEMU mps2-an386 against the host build.
#
# The replay-file tests run anywhere. The QEMU test needs the cross build's images: CI builds
# the cortex-m4f preset before the tests; a missing image fails the test with a message.
set(FLEET_TARGET_BUILD_DIR ${PROJECT_SOURCE_DIR}/build/cortex-m4f CACHE PATH
    "Cross build (cortex-m4f preset) whose QEMU images the target tests run")

fleet_add_cpputest(test_replay_file LABEL target
    SOURCES test_replay_file.cpp
    LIBS fleet_replay_core)

# The whole chain on ci_small: mission -> replay files -> QEMU images and host twin -> equal
# outputs and one icount row per step. Budgets are reported, not asserted (--no-budget): this
# test is about the target computing what the host computes.
add_test(NAME qemu_replay_ci_small
    COMMAND ${FLEET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_qemu_replay.py
        --target-build ${FLEET_TARGET_BUILD_DIR} --host-build ${PROJECT_BINARY_DIR}
        --out ${CMAKE_CURRENT_BINARY_DIR}/qemu_replay_ci_small)
set_tests_properties(qemu_replay_ci_small PROPERTIES LABELS target TIMEOUT 280)

# The paper's fleet (20 UAVs + 20 UGVs) on the images: outputs equal as above, and every step of
# UAV 0, UGV 0, the monitor with phi1-phi4 and with the full spec within its instruction budget.
add_test(NAME qemu_replay_paper_budgets
    COMMAND ${FLEET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_qemu_replay.py --paper
        --target-build ${FLEET_TARGET_BUILD_DIR} --host-build ${PROJECT_BINARY_DIR}
        --out ${CMAKE_CURRENT_BINARY_DIR}/qemu_replay_paper)
set_tests_properties(qemu_replay_paper_budgets PROPERTIES LABELS target TIMEOUT 280 COST 23)
