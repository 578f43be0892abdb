# STM32F446RE (Nucleo-F446RE) board support. Portable parts build everywhere (the host tests
# in tests/stm32f446 run the drivers against simulated register blocks); startup, vectors and
# board bring-up only when cross-compiling. The flash images are in targets/stm32f446.

# --- portable: register layouts, clock tree, bit timing, bxCAN driver, clock init, cycle clock
add_library(fleet_stm32f446 STATIC
    src/bxcan_port.cpp
    src/clock_init.cpp)
target_include_directories(fleet_stm32f446 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fleet_stm32f446 PUBLIC fleet_hal fleet_cortex_m_headers)
fleet_firmware_options(fleet_stm32f446)

set(FLEET_STM32F446_LD ${CMAKE_CURRENT_SOURCE_DIR}/stm32f446re.ld CACHE INTERNAL "Linker script of the STM32F446RE")
set(FLEET_STM32F446_CAN_PINS PA11_PA12 CACHE STRING "CAN1 pins: PA11_PA12 (CN10) or PB8_PB9 (D15/D14)")
set_property(CACHE FLEET_STM32F446_CAN_PINS PROPERTY STRINGS PA11_PA12 PB8_PB9)

if(NOT CMAKE_CROSSCOMPILING)
    return()
endif()

# --- target: bring-up, handlers, device vectors (OBJECT: the vector table must always link)
add_library(fleet_stm32f446_board OBJECT
    src/board.cpp
    src/vectors.cpp)
target_link_libraries(fleet_stm32f446_board PUBLIC fleet_stm32f446 fleet_cortex_m_headers)
fleet_firmware_options(fleet_stm32f446_board)
if(FLEET_STM32F446_CAN_PINS STREQUAL "PB8_PB9")
    target_compile_definitions(fleet_stm32f446_board PRIVATE FLEET_STM32F446_CAN_PINS_PB8_PB9)
elseif(NOT FLEET_STM32F446_CAN_PINS STREQUAL "PA11_PA12")
    message(FATAL_ERROR "FLEET_STM32F446_CAN_PINS must be PA11_PA12 or PB8_PB9")
endif()
