# The baseline controllers of Table 1 (NBC, HOSM, PI/Kanayama) and their building blocks: unit behaviour and
# closed-loop tracking of the paper scenario.
diffbot_add_gtest(controller_tests
  SOURCES
    baseline_support_test.cpp
    hon_test.cpp
    nbc_test.cpp
    hosm_test.cpp
    pi_kanayama_test.cpp
  LIBS diffbot_core diffbot_sim
  LABELS controllers closed_loop)

# Every baseline, and the control task around each, compiled in float32 under the firmware warning set with
# -fno-exceptions -fno-rtti on every host build (the Cortex-M4F build instantiates them in
# firmware/board/common/src/core_instances.cpp).
if(DIFFBOT_BUILD_TESTS)
  add_library(diffbot_baselines_check OBJECT baselines_instance.cpp)
  target_link_libraries(diffbot_baselines_check PRIVATE diffbot_app)
  target_compile_options(diffbot_baselines_check PRIVATE -fno-exceptions -fno-rtti)
  diffbot_firmware_warnings(diffbot_baselines_check)
endif()

# Cost of one tick of every controller (Google Benchmark; not a ctest test).
if(DIFFBOT_BUILD_BENCHMARKS)
  add_executable(bench_controllers bench_controllers.cpp)
  target_link_libraries(bench_controllers PRIVATE diffbot_sim benchmark::benchmark benchmark::benchmark_main)
  target_include_directories(bench_controllers PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  diffbot_host_warnings(bench_controllers)
endif()
