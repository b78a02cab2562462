# Tests of the MCU layer on the host: the board's hardware-independent code, the link-map check, and the
# emulated Cortex-M4F image (from the host build's nested cross build, see DiffbotCrossBuild) against the
# double host build.
diffbot_add_gtest(mcu_spsc_ring_test SOURCES spsc_ring_test.cpp LIBS diffbot_board_common LABELS mcu)
diffbot_add_gtest(mcu_text_format_test SOURCES text_format_test.cpp LIBS diffbot_board_common LABELS mcu)
diffbot_add_gtest(mcu_bxcan_test SOURCES bxcan_test.cpp LIBS diffbot_board_f446_logic LABELS mcu)
diffbot_add_gtest(mcu_clock_tree_test SOURCES clock_tree_test.cpp LIBS diffbot_board_f446_logic LABELS mcu)

if(NOT DIFFBOT_BUILD_TESTS)
  return()
endif()

# The link-map check must reject heap, stdio (board image) and exception-handling code.
set(_check ${PROJECT_SOURCE_DIR}/firmware/board/common/check_link_map.cmake)
set(_maps ${CMAKE_CURRENT_SOURCE_DIR}/data)
add_test(NAME mcu.link_map_check.accepts_clean_map
         COMMAND ${CMAKE_COMMAND} -DMAP=${_maps}/clean.map -DNO_STDIO=ON -P ${_check})
add_test(NAME mcu.link_map_check.rejects_heap COMMAND ${CMAKE_COMMAND} -DMAP=${_maps}/heap.map -P ${_check})
add_test(NAME mcu.link_map_check.rejects_stdio_in_board_image
         COMMAND ${CMAKE_COMMAND} -DMAP=${_maps}/stdio.map -DNO_STDIO=ON -P ${_check})
add_test(NAME mcu.link_map_check.rejects_exception_handling
         COMMAND ${CMAKE_COMMAND} -DMAP=${_maps}/exceptions.map -P ${_check})
set_tests_properties(mcu.link_map_check.rejects_heap mcu.link_map_check.rejects_stdio_in_board_image
                     mcu.link_map_check.rejects_exception_handling PROPERTIES WILL_FAIL TRUE)
set_tests_properties(mcu.link_map_check.accepts_clean_map mcu.link_map_check.rejects_heap
                     mcu.link_map_check.rejects_stdio_in_board_image mcu.link_map_check.rejects_exception_handling
                     PROPERTIES LABELS "unit;mcu")

# The emulated run under QEMU and its comparison with the host build; only where the image is built.
if(NOT DIFFBOT_EMULATED_IMAGE)
  return()
endif()
find_program(DIFFBOT_QEMU_SYSTEM_ARM qemu-system-arm)
if(NOT DIFFBOT_QEMU_SYSTEM_ARM)
  message(STATUS "tests/mcu: qemu-system-arm not found (Debian: qemu-system-arm), emulated-MCU tests not registered")
  return()
endif()
set(_emulated_output ${CMAKE_CURRENT_BINARY_DIR}/emulated_output.txt)
add_test(NAME mcu.emulated_run
         COMMAND ${CMAKE_COMMAND} -DQEMU=${DIFFBOT_QEMU_SYSTEM_ARM} -DIMAGE=${DIFFBOT_EMULATED_IMAGE}
                 -DOUTPUT=${_emulated_output} -DTIMEOUT=240 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_emulated.cmake)
set_tests_properties(mcu.emulated_run PROPERTIES FIXTURES_SETUP mcu_emulated LABELS "mcu" TIMEOUT 300)

add_executable(mcu_emulated_loop_test emulated_loop_test.cpp)
target_link_libraries(mcu_emulated_loop_test PRIVATE diffbot_sim GTest::gtest GTest::gtest_main)
target_compile_definitions(mcu_emulated_loop_test PRIVATE DIFFBOT_EMULATED_OUTPUT="${_emulated_output}")
diffbot_host_warnings(mcu_emulated_loop_test)
# Named mcu.* like the run it checks, so -R mcu selects both.
gtest_discover_tests(mcu_emulated_loop_test TEST_PREFIX mcu.
                     PROPERTIES LABELS "mcu" FIXTURES_REQUIRED mcu_emulated DISCOVERY_TIMEOUT 60)
