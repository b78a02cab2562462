# Vision pipeline and rendered camera: one test file per header, plus the benchmarks. Each test links only
# the library it exercises: the image type, the pipeline, or the rendered camera with its glue to the
# pipeline (sim/camera).
diffbot_add_gtest(vision_image_tests SOURCES image_test.cpp png_io_test.cpp LIBS diffbot_image)

find_package(nlohmann_json 3 REQUIRED)
diffbot_add_gtest(vision_library_tests
  SOURCES hsv_test.cpp colour_mask_test.cpp segmentation_test.cpp moore_trace_test.cpp shape_test.cpp
          centroid_test.cpp circle_detector_test.cpp stereo_match_test.cpp triangulation_test.cpp
          correspondence_test.cpp rigid_fit_test.cpp pose_conversion_test.cpp can_reference_sink_test.cpp
          report_format_test.cpp yuyv_test.cpp mjpeg_test.cpp side_by_side_test.cpp frame_pairer_test.cpp
  LIBS diffbot_vision diffbot_vision_capture nlohmann_json::nlohmann_json)

# These render their input.
diffbot_add_gtest(vision_render_tests
  SOURCES stereo_camera_test.cpp camera_bridge_test.cpp reference_sink_test.cpp yuyv_pipeline_test.cpp
  LIBS diffbot_camera diffbot_vision_capture)

# The vision node on rendered frames, over the whole paper scenario.
diffbot_add_gtest(vision_node_tests SOURCES vision_node_test.cpp LIBS diffbot_camera LABELS closed_loop)

# The pose grid renders ~170 stereo pairs: slow under the sanitizers.
diffbot_add_gtest(vision_stereo_pipeline_test SOURCES stereo_pipeline_test.cpp LIBS diffbot_camera
                  LABELS slow)

# The command-line node, run as a process.
diffbot_add_gtest(vision_cli_test SOURCES vision_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
if(TARGET vision_cli_test)
  target_compile_definitions(vision_cli_test PRIVATE DIFFBOT_VISION_CLI="$<TARGET_FILE:diffbot-vision>"
                                                     DIFFBOT_VISION_SIM_CLI="$<TARGET_FILE:diffbot-vision-sim>")
  add_dependencies(vision_cli_test diffbot-vision diffbot-vision-sim)
endif()

# diffbot-calibrate as a process, on diffbot-render-chessboards' pairs (~15 s).
diffbot_add_gtest(vision_calibrate_cli_test SOURCES calibrate_cli_test.cpp
                  LIBS nlohmann_json::nlohmann_json diffbot_image LABELS slow)
if(TARGET vision_calibrate_cli_test)
  target_compile_definitions(
    vision_calibrate_cli_test PRIVATE DIFFBOT_VISION_SIM_CLI="$<TARGET_FILE:diffbot-vision-sim>"
                                      DIFFBOT_CALIBRATE_CLI="$<TARGET_FILE:diffbot-calibrate>"
                                      DIFFBOT_RENDER_CHESSBOARDS_CLI="$<TARGET_FILE:diffbot-render-chessboards>")
  add_dependencies(vision_calibrate_cli_test diffbot-vision-sim diffbot-calibrate diffbot-render-chessboards)
endif()

# Benchmarks (not tests): run build/host/bin/bench_vision and bench_camera by hand.
if(DIFFBOT_BUILD_BENCHMARKS)
  foreach(b bench_vision bench_camera)
    add_executable(${b} ${b}.cpp)
    target_link_libraries(${b} PRIVATE diffbot_camera diffbot_stereo_calibration benchmark::benchmark
                                       benchmark::benchmark_main)
    diffbot_host_warnings(${b})
  endforeach()
endif()

# Calibration and rectification (OpenCV): the lens model against OpenCV, the calibration file, the
# rectifier; and the chain rendered chessboards -> calibration -> rectified pose grid (slow).
diffbot_add_gtest(vision_calibration_tests SOURCES calibration_test.cpp
                  LIBS diffbot_stereo_calibration diffbot_camera)
diffbot_add_gtest(vision_calibrated_pipeline_test SOURCES calibrated_pipeline_test.cpp
                  LIBS diffbot_stereo_calibration diffbot_camera LABELS slow)
