# QEMU mps2-an386 (Cortex-M4F) board support: the CMSDK timer, the memory map and IcountClock
# (hal::Clock on timer 0), header-only and usable on the host too, and the board's linker
# script. The images, their bring-up and the replay harness are in targets/qemu_mps2.
add_library(fleet_qemu_mps2 INTERFACE)
target_include_directories(fleet_qemu_mps2 INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fleet_qemu_mps2 INTERFACE fleet_hal fleet_cortex_m_headers)

set(FLEET_QEMU_MPS2_LD ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld CACHE INTERNAL "Linker script of the mps2-an386 board")
