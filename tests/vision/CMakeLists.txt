# Vision pipeline and rendered camera: one test file per header, plus the benchmarks. Each test links only
# the library it exercises: the image type, the pipeline, or the rendered camera with its glue to the
# pipeline (sim/camera).
foreach(t image png_io)
  diffbot_add_gtest(vision_${t}_test SOURCES ${t}_test.cpp LIBS diffbot_image)
endforeach()

set(_library_tests
  hsv colour_mask segmentation moore_trace shape centroid circle_detector stereo_match triangulation
  correspondence rigid_fit pose_conversion reference_sink can_reference_sink)
foreach(t ${_library_tests})
  diffbot_add_gtest(vision_${t}_test SOURCES ${t}_test.cpp LIBS diffbot_vision)
endforeach()

# These render their input.
foreach(t stereo_camera camera_bridge vision_node)
  diffbot_add_gtest(vision_${t}_test SOURCES ${t}_test.cpp LIBS diffbot_camera)
endforeach()

# The pose grid renders ~170 stereo pairs: slow under the sanitizers.
diffbot_add_gtest(vision_stereo_pipeline_test SOURCES stereo_pipeline_test.cpp LIBS diffbot_camera
                  LABELS slow)

find_package(nlohmann_json 3 REQUIRED)
diffbot_add_gtest(vision_report_format_test SOURCES report_format_test.cpp
                  LIBS diffbot_vision nlohmann_json::nlohmann_json)

# The command-line node, run as a process.
diffbot_add_gtest(vision_cli_test SOURCES vision_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
if(TARGET vision_cli_test)
  target_compile_definitions(vision_cli_test PRIVATE DIFFBOT_VISION_CLI="$<TARGET_FILE:diffbot-vision>")
  add_dependencies(vision_cli_test diffbot-vision)
endif()

# Benchmarks (not tests): run build/host/bin/bench_vision and bench_camera by hand.
if(DIFFBOT_BUILD_BENCHMARKS)
  foreach(b bench_vision bench_camera)
    add_executable(${b} ${b}.cpp)
    target_link_libraries(${b} PRIVATE diffbot_camera benchmark::benchmark benchmark::benchmark_main)
    diffbot_host_warnings(${b})
  endforeach()
endif()
