# Board support and firmware images.
#   cross build (the cortex-m4f preset, or the host build's nested one in <host build>/cortex-m4f): the
#   emulated image for QEMU mps2-an386, the board support library for NUCLEO-F446RE, the bring-up and the
#   board images, all in the cross build tree's bin/.
#   host build: the hardware-independent parts (ring, bxCAN bit timing, filter and mailbox encoding) as
#   libraries for tests/mcu.
add_library(diffbot_board_common INTERFACE)
target_include_directories(diffbot_board_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common/include)
target_link_libraries(diffbot_board_common INTERFACE diffbot_hal)
target_compile_features(diffbot_board_common INTERFACE cxx_std_20)

if(CMAKE_CROSSCOMPILING)
  include(${CMAKE_CURRENT_SOURCE_DIR}/image.cmake)

  # Freestanding runtime shared by every image: start-up, __assert_func, abort and friends.
  add_library(diffbot_board_runtime OBJECT common/src/runtime.cpp common/src/reset.c)
  target_link_libraries(diffbot_board_runtime PUBLIC diffbot_board_common)
  diffbot_firmware_warnings(diffbot_board_runtime)

  # The controller core for the target under the strict warning set: explicit instantiation of Ionc<float>
  # and the other templates the task uses makes every member function compile.
  add_library(diffbot_core_target_check STATIC common/src/core_instances.cpp)
  target_link_libraries(diffbot_core_target_check PRIVATE diffbot_core)
  diffbot_firmware_warnings(diffbot_core_target_check)

  add_subdirectory(mps2_an386)
endif()

add_subdirectory(nucleo_f446re)
