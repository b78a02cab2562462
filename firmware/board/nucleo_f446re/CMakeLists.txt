# NUCLEO-F446RE (STM32F446RE, Cortex-M4F at 180 MHz, bxCAN). The register encoding, bit timing and the CAN
# backend's logic are header-only and also build on the host for tests/mcu; the board code and images are
# cross-build only.
add_library(diffbot_board_f446_logic INTERFACE)
target_include_directories(diffbot_board_f446_logic INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(diffbot_board_f446_logic INTERFACE diffbot_board_common diffbot_hal)

if(NOT CMAKE_CROSSCOMPILING)
  return()
endif()

# Object libraries (this and diffbot_board_runtime, linked by each image directly): startup.cpp (the vector
# table) is referenced by nothing and would be left out of an
# archive.
add_library(diffbot_board_nucleo_f446re OBJECT board.cpp fault.cpp startup.cpp)
target_include_directories(diffbot_board_nucleo_f446re PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(diffbot_board_nucleo_f446re PUBLIC diffbot_board_f446_logic diffbot_board_runtime)
target_compile_options(diffbot_board_nucleo_f446re PRIVATE ${DIFFBOT_IMAGE_OPTIMIZATION})
diffbot_firmware_warnings(diffbot_board_nucleo_f446re)

set(_ld ${CMAKE_CURRENT_SOURCE_DIR}/stm32f446re.ld)

# Bring-up image: the board with a stand-in task, buildable before firmware/app exists.
add_executable(diffbot-nucleo-f446re-bringup bringup_main.cpp)
target_link_libraries(diffbot-nucleo-f446re-bringup PRIVATE diffbot_board_nucleo_f446re diffbot_board_runtime diffbot_core)
target_compile_options(diffbot-nucleo-f446re-bringup PRIVATE ${DIFFBOT_IMAGE_OPTIMIZATION})
diffbot_firmware_warnings(diffbot-nucleo-f446re-bringup)
diffbot_add_image(diffbot-nucleo-f446re-bringup LINKER_SCRIPT ${_ld} NO_STDIO)

# The board image with the real control task.
add_executable(diffbot-nucleo-f446re main.cpp)
target_link_libraries(diffbot-nucleo-f446re PRIVATE diffbot_board_nucleo_f446re diffbot_board_runtime diffbot_app
                      diffbot_build_profile)
target_compile_options(diffbot-nucleo-f446re PRIVATE ${DIFFBOT_IMAGE_OPTIMIZATION})
diffbot_firmware_warnings(diffbot-nucleo-f446re)
diffbot_add_image(diffbot-nucleo-f446re LINKER_SCRIPT ${_ld} NO_STDIO)
# Which drive link the image configures at start (both are in the image): docs/drives.md.
set(DIFFBOT_NUCLEO_DRIVE native CACHE STRING "Drives of the NUCLEO image: native or vesc")
set_property(CACHE DIFFBOT_NUCLEO_DRIVE PROPERTY STRINGS native vesc)
if(NOT DIFFBOT_NUCLEO_DRIVE MATCHES "^(native|vesc)$")
  message(FATAL_ERROR "DIFFBOT_NUCLEO_DRIVE must be native or vesc, not '${DIFFBOT_NUCLEO_DRIVE}'")
endif()
if(DIFFBOT_NUCLEO_DRIVE STREQUAL "vesc")
  target_compile_definitions(diffbot-nucleo-f446re PRIVATE DIFFBOT_NUCLEO_DRIVE_VESC=1)
endif()
