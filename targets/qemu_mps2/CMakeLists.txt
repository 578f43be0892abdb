# QEMU mps2-an386 images and the frame-replay harness (README.md), on the board support of
# hal/qemu_mps2.
#
# replay/ is portable (firmware rules, no OS, no heap) and builds everywhere: the images run
# it on the emulated target, the host twin (tools/qemu_replay) in the host builds.
add_library(fleet_replay_core STATIC
    replay/src/replay_file.cpp
    replay/src/replay_port.cpp
    replay/src/replay_config.cpp
    replay/src/replay_run.cpp
    replay/src/replay_session.cpp
    replay/src/run_uav.cpp
    replay/src/run_ugv.cpp
    replay/src/run_monitor.cpp)
target_include_directories(fleet_replay_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/replay/include)
target_link_libraries(fleet_replay_core PUBLIC fleet_firmware)
fleet_firmware_options(fleet_replay_core)

if(NOT CMAKE_CROSSCOMPILING)
    return()
endif()

# Target: bring-up and fault handlers, semihosting files, the start-up calibration.
# OBJECT: the fault handlers and the IRQ table override the startup file's weak symbols, so
# they must always be linked (an archive member would only be pulled in by a reference).
add_library(fleet_qemu_mps2_board OBJECT board/board.cpp board/semihosting.cpp board/calibration.cpp)
target_include_directories(fleet_qemu_mps2_board PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/board/include)
target_link_libraries(fleet_qemu_mps2_board PUBLIC fleet_qemu_mps2 fleet_cortex_m_headers fleet_replay_core)
fleet_firmware_options(fleet_qemu_mps2_board)

# One image per role, same main(), the role fixed at compile time.
foreach(role uav ugv monitor)
    string(TOUPPER ${role} ROLE)
    fleet_add_firmware_image(fleet_${role}_qemu
        LINKER_SCRIPT ${FLEET_QEMU_MPS2_LD}
        SOURCES board/image_main.cpp
        LIBS fleet_qemu_mps2_board fleet_replay_core)
    target_compile_definitions(fleet_${role}_qemu PRIVATE FLEET_QEMU_ROLE_${ROLE})
endforeach()
