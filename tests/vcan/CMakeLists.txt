# Two processes over a real vcan0 (native, or inside User-Mode Linux via tools/vcan).
# Off in the ASan preset: ASan reserves shadow memory far beyond the 512 GB address
# space of a User-Mode Linux process, so these run from the host-release build.

add_executable(vcan_peer vcan_peer.cpp)
target_include_directories(vcan_peer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vcan_peer PRIVATE fleet_core fleet_can_codecs fleet_hal_linux)

if(FLEET_VCAN_TESTS)
    fleet_release_test_needs(vcan_peer)
    add_test(NAME vcan_two_process_exchange
        COMMAND ${PROJECT_SOURCE_DIR}/tools/vcan --
            ${CMAKE_CURRENT_SOURCE_DIR}/run_exchange.sh $<TARGET_FILE:vcan_peer>
            ${CMAKE_CURRENT_BINARY_DIR}/exchange 4000)
    set_tests_properties(vcan_two_process_exchange PROPERTIES LABELS "vcan;release" TIMEOUT 300)
endif()

add_executable(batch_peer batch_peer.cpp)
target_link_libraries(batch_peer PRIVATE fleet_hal_linux)

if(FLEET_VCAN_TESTS)
    fleet_release_test_needs(batch_peer)
    add_test(NAME vcan_batched_lockstep
        COMMAND ${PROJECT_SOURCE_DIR}/tools/vcan --
            ${CMAKE_CURRENT_SOURCE_DIR}/run_batch.sh $<TARGET_FILE:batch_peer> ${CMAKE_CURRENT_BINARY_DIR}/batch 300)
    set_tests_properties(vcan_batched_lockstep PROPERTIES LABELS "vcan;release" TIMEOUT 300)
endif()
