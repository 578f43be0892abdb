# STM32F446 board support on the host: the bxCAN driver against a behavioural model of the
# controller's registers, bit timing, clock tree and clock init, the cycle clock; and the
# images' configuration against the host's for the same scenario.
fleet_add_cpputest(test_stm32f446_drivers LABEL hal
    SOURCES
        bxcan_model.cpp
        test_bit_timing.cpp
        test_clock_tree.cpp
        test_cycle_clock.cpp
        test_bxcan_modes.cpp
        test_bxcan_tx.cpp
        test_bxcan_rx.cpp
        test_bxcan_filters.cpp
        test_bxcan_errors.cpp
    LIBS fleet_stm32f446 fleet_firmware)

list(JOIN FLEET_STM32F446_MONITOR_FORMULAS "," image_formulas)
fleet_add_cpputest(test_stm32f446_images LABEL hal
    SOURCES
        test_image_configs.cpp
        test_monitor_image_spec.cpp
    LIBS fleet_stm32f446_image_config fleet_sim_core)
target_compile_definitions(test_stm32f446_images PRIVATE
    FLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FLEET_IMAGE_SCENARIO="${FLEET_STM32F446_SCENARIO}"
    FLEET_IMAGE_MONITOR_FORMULAS="${image_formulas}")

# The generated image configs of the other scenarios too (moving obstacles, formation with
# inter-UGV rows, the small CI fleet): every field equal to the host's for that file.
foreach(scenario ci_small dense_obstacles formation)
    set(dir ${CMAKE_CURRENT_BINARY_DIR}/configs_${scenario})
    fleet_node_config_table(${dir}/fleet_image/node_configs.hpp
        SCENARIO ${PROJECT_SOURCE_DIR}/sim_host/scenarios/${scenario}.json)
    fleet_add_cpputest(test_stm32f446_image_configs_${scenario} LABEL hal
        SOURCES test_image_configs.cpp ${dir}/fleet_image/node_configs.hpp
        LIBS fleet_sim_core)
    target_include_directories(test_stm32f446_image_configs_${scenario} PRIVATE ${dir})
    target_compile_definitions(test_stm32f446_image_configs_${scenario} PRIVATE
        FLEET_IMAGE_SCENARIO="${PROJECT_SOURCE_DIR}/sim_host/scenarios/${scenario}.json")
endforeach()
