# Host builds: the Cortex-M4F images (board, bring-up, emulated) from a nested cross build of this source tree,
# so one host build gives ctest the emulated image and CI the board image with its link-map and size checks.
# Same settings as the cortex-m4f preset, which stays the way to build only the images (for flashing).
#   DIFFBOT_EMULATED_IMAGE  the emulated image, or empty when no cross toolchain is installed
option(DIFFBOT_CROSS_BUILD "Host builds: also build the Cortex-M4F images when arm-none-eabi-g++ is installed" ON)

set(DIFFBOT_EMULATED_IMAGE "")
if(NOT DIFFBOT_CROSS_BUILD)
  message(STATUS "DIFFBOT_CROSS_BUILD is OFF: no Cortex-M4F images, emulated-MCU tests not registered")
  return()
endif()
find_program(DIFFBOT_ARM_CXX arm-none-eabi-g++)
if(NOT DIFFBOT_ARM_CXX)
  message(STATUS "arm-none-eabi-g++ not found (Debian: gcc-arm-none-eabi, libstdc++-arm-none-eabi-newlib): "
                 "no Cortex-M4F images, emulated-MCU tests not registered")
  return()
endif()

include(ExternalProject)
set(DIFFBOT_CROSS_BINARY_DIR ${CMAKE_BINARY_DIR}/cortex-m4f)
set(DIFFBOT_EMULATED_IMAGE ${DIFFBOT_CROSS_BINARY_DIR}/bin/diffbot-emulated.elf)
ExternalProject_Add(diffbot_cortex_m4f
  SOURCE_DIR ${PROJECT_SOURCE_DIR}
  BINARY_DIR ${DIFFBOT_CROSS_BINARY_DIR}
  CMAKE_ARGS
    --toolchain ${PROJECT_SOURCE_DIR}/toolchains/cortex-m4f.cmake
    -DCMAKE_BUILD_TYPE=MinSizeRel
    -DDIFFBOT_BUILD_TESTS=OFF
    -DDIFFBOT_BUILD_BENCHMARKS=OFF
    -DDIFFBOT_WERROR=${DIFFBOT_WERROR}
    -DDIFFBOT_ROBOT=${DIFFBOT_ROBOT}
  # Ninja's no-op is fast, and the nested build tracks the firmware sources itself.
  BUILD_ALWAYS ON
  BUILD_BYPRODUCTS ${DIFFBOT_EMULATED_IMAGE}
  INSTALL_COMMAND ""
  # Streams the cross build's compiler and size output instead of holding it until the step ends.
  USES_TERMINAL_CONFIGURE ON
  USES_TERMINAL_BUILD ON)
