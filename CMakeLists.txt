cmake_minimum_required(VERSION 3.25)
project(diffbot VERSION 0.1.0 DESCRIPTION "Neural inverse optimal control for a differential-drive robot"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DIFFBOT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(DIFFBOT_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(DIFFBOT_BUILD_FUZZERS "Build the libFuzzer targets (clang only)" OFF)
option(DIFFBOT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# Every executable, firmware images included, in one directory per build tree: tests and scripts find them
# there whichever folder defines them.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(DiffbotWarnings)
include(DiffbotEigen)

if(DIFFBOT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Components. Each directory owns its targets.
add_subdirectory(firmware)
add_subdirectory(hal)

if(CMAKE_CROSSCOMPILING)
  # The emulated closed-loop images: a test rig of the simulator, built for the emulated Cortex-M4F.
  add_subdirectory(sim/emulated_mcu)
else()
  # The Cortex-M4F images as a nested cross build of this tree; sets DIFFBOT_EMULATED_IMAGE for tests/mcu.
  include(DiffbotCrossBuild)
  add_subdirectory(sim)
  add_subdirectory(host_tools)
  if(DIFFBOT_BUILD_TESTS OR DIFFBOT_BUILD_BENCHMARKS OR DIFFBOT_BUILD_FUZZERS)
    enable_testing()
    add_subdirectory(tests)
  endif()
endif()

# The link graph tests/architecture checks against the layer rule (docs/architecture.md).
include(DiffbotLinkGraph)
diffbot_write_link_graph(${CMAKE_BINARY_DIR}/link_graph.tsv)
