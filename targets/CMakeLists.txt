# Firmware images and their wiring: the node code (firmware/) on a board's drivers (hal/).
add_subdirectory(stm32f446)
add_subdirectory(qemu_mps2)
