# STM32F446RE (Nucleo-F446RE) flash images: the node code on the board support of
# hal/stm32f446. The image configuration (scenario -> node configs, embedded spec) builds on
# the host too, for the tests in tests/stm32f446; the images only when cross-compiling.

# --- image configuration: scenario -> node configs, embedded spec
set(FLEET_STM32F446_SCENARIO ${PROJECT_SOURCE_DIR}/sim_host/scenarios/paper_default.json
    CACHE FILEPATH "Scenario whose configuration the STM32F446 images carry")
set(FLEET_STM32F446_NODE_INDEX 0 CACHE STRING "Vehicle index of the UAV and UGV images")
set(FLEET_STM32F446_STACK_SIZE 8192 CACHE STRING "Main stack of the STM32F446 UAV and UGV images, bytes (multiple of 8)")
# The monitor's engine plans and bounds by recursion over the formula tree, bounded by
# kMaxFormulaDepth = 32 levels (~230 B each): about 13 KB worst case (tools/firmware_budget).
set(FLEET_STM32F446_MONITOR_STACK_SIZE 16384 CACHE STRING "Main stack of the STM32F446 monitor image, bytes (multiple of 8)")
set(FLEET_STM32F446_MONITOR_CELLS 1024 CACHE STRING "SaSTL engine cells (4 bytes each) of the STM32F446 monitor image")
# The monitor image's formulas (specs/phi.sastl): the paper's four and UGV separation. The
# host-analysis variants (phi1_exists, phi2_alg1, phi4_stay: 8 300 cells, 33 KB, for the
# reach-and-stay window) are left to the host monitor; add them here with the cells to match.
set(FLEET_STM32F446_MONITOR_FORMULAS "phi1;phi2;phi3;phi4;ugv_separation" CACHE STRING
    "Formulas of specs/phi.sastl the STM32F446 monitor image evaluates")
option(FLEET_STM32F446_WATCHDOG "Start the independent watchdog in the STM32F446 images" ON)

# The node configurations written on the host from the scenario by the simulator's own mapping
# (tools/node_config_table, sim_host/apps/node_params.hpp): fleet_image/node_configs.hpp.
set(image_generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${image_generated})
fleet_node_config_table(${image_generated}/fleet_image/node_configs.hpp SCENARIO ${FLEET_STM32F446_SCENARIO})

# The monitor's spec compiled on the host into a constant (tools/spec_table): it sits in
# flash, and the image needs neither the parser nor its stack (33 levels x ~1 KB).
fleet_spec_table(${image_generated}/mission_spec_table.cpp
    SPEC ${PROJECT_SOURCE_DIR}/specs/phi.sastl
    SCENARIO ${FLEET_STM32F446_SCENARIO}
    SYMBOL kMissionSpec
    FORMULAS ${FLEET_STM32F446_MONITOR_FORMULAS})

add_library(fleet_stm32f446_image_config STATIC
    ${image_generated}/mission_spec_table.cpp
    ${image_generated}/fleet_image/node_configs.hpp)
target_include_directories(fleet_stm32f446_image_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${image_generated})
target_link_libraries(fleet_stm32f446_image_config PUBLIC fleet_firmware)
target_compile_definitions(fleet_stm32f446_image_config PUBLIC FLEET_IMAGE_MONITOR_CELLS=${FLEET_STM32F446_MONITOR_CELLS})
fleet_firmware_options(fleet_stm32f446_image_config)

if(NOT CMAKE_CROSSCOMPILING)
    return()
endif()

# --- the three images: <name>.elf/.bin/.hex/.map in this folder of the build tree, each
# checked against the chip's flash, RAM and stack budgets (tools/firmware_budget)
include(${PROJECT_SOURCE_DIR}/tools/firmware_budget/FirmwareBudget.cmake)
foreach(role uav ugv monitor)
    set(image fleet_${role}_stm32f446)
    set(stack_size ${FLEET_STM32F446_STACK_SIZE})
    if(role STREQUAL "monitor")
        set(stack_size ${FLEET_STM32F446_MONITOR_STACK_SIZE})
    endif()
    fleet_add_firmware_image(${image}
        LINKER_SCRIPT ${FLEET_STM32F446_LD}
        SOURCES images/${role}_main.cpp images/image_status.cpp
        LIBS fleet_stm32f446_board fleet_stm32f446_image_config fleet_stm32f446 fleet_firmware
        LINK_OPTIONS -Wl,--defsym=__stack_size=${stack_size})
    target_compile_definitions(${image} PRIVATE
        FLEET_IMAGE_NODE_INDEX=${FLEET_STM32F446_NODE_INDEX}
        FLEET_IMAGE_WATCHDOG=$<BOOL:${FLEET_STM32F446_WATCHDOG}>)
    fleet_check_firmware_budget(${image})
endforeach()
