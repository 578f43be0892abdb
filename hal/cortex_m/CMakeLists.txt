# Generic Cortex-M4F core layer: core registers (SCB, SysTick, NVIC, DWT, DEMCR), startup,
# common linker sections, and fleet_add_firmware_image(). Boards (hal/stm32f446,
# hal/qemu_mps2) build on it; the images (targets/) link through fleet_add_firmware_image().

# Headers only (register layouts, masks, intrinsics that are no-ops off target): usable on the
# host too, e.g. by board code that is tested against simulated register blocks.
add_library(fleet_cortex_m_headers INTERFACE)
target_include_directories(fleet_cortex_m_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(fleet_cortex_m_headers INTERFACE cxx_std_17)

if(NOT CMAKE_CROSSCOMPILING)
    return()
endif()

# An OBJECT library, so the vector table and Reset_Handler are always linked (a static archive
# member would only be pulled in by an undefined reference).
add_library(fleet_cortex_m OBJECT startup.cpp)
target_link_libraries(fleet_cortex_m PUBLIC fleet_cortex_m_headers)
fleet_firmware_options(fleet_cortex_m)
# Keep the .data/.bss loops as loops: memcpy/memset are not to be called before .data exists.
target_compile_options(fleet_cortex_m PRIVATE -fno-tree-loop-distribute-patterns)

set(FLEET_CORTEX_M_LD_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "Folder of cortex_m_sections.ld")

# fleet_add_firmware_image(<name> LINKER_SCRIPT <board.ld> SOURCES ... [LIBS ...] [LINK_OPTIONS ...])
# Links <name>.elf (startup + vectors from fleet_cortex_m, no start files, newlib-nano, no
# syscalls, no heap), writes <name>.map, prints the memory use, and produces <name>.bin and
# <name>.hex next to the .elf. Any reference to malloc/_sbrk or a syscall fails the link.
function(fleet_add_firmware_image name)
    cmake_parse_arguments(ARG "" "LINKER_SCRIPT" "SOURCES;LIBS;LINK_OPTIONS" ${ARGN})
    if(NOT ARG_LINKER_SCRIPT)
        message(FATAL_ERROR "fleet_add_firmware_image(${name}): LINKER_SCRIPT is required")
    endif()
    add_executable(${name} ${ARG_SOURCES})
    set(out_dir ${CMAKE_CURRENT_BINARY_DIR})
    set_target_properties(${name} PROPERTIES SUFFIX ".elf" RUNTIME_OUTPUT_DIRECTORY ${out_dir}
        LINK_DEPENDS "${ARG_LINKER_SCRIPT};${FLEET_CORTEX_M_LD_DIR}/cortex_m_sections.ld")
    fleet_firmware_options(${name})
    target_compile_options(${name} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-threadsafe-statics>)
    target_link_libraries(${name} PRIVATE fleet_cortex_m ${ARG_LIBS})
    target_link_options(${name} PRIVATE
        -T${ARG_LINKER_SCRIPT}
        -L${FLEET_CORTEX_M_LD_DIR}
        -nostartfiles
        --specs=nano.specs
        -Wl,--gc-sections
        -Wl,-Map=${out_dir}/${name}.map
        -Wl,--print-memory-usage
        -Wl,--no-warn-rwx-segments
        ${ARG_LINK_OPTIONS})
    add_custom_command(TARGET ${name} POST_BUILD
        COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${name}> ${out_dir}/${name}.bin
        COMMAND ${CMAKE_OBJCOPY} -O ihex $<TARGET_FILE:${name}> ${out_dir}/${name}.hex
        COMMAND ${CMAKE_SIZE} $<TARGET_FILE:${name}>
        BYPRODUCTS ${out_dir}/${name}.bin ${out_dir}/${name}.hex
        VERBATIM)
endfunction()
