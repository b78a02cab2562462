# The companion vision node: the stereo pipeline of paper section 6 (diffbot_vision), the image type and PNG
# I/O it shares with the renderer (diffbot_image) and the command-line node (diffbot-vision). The renderer
# and its glue to the pipeline are sim/camera (diffbot_camera): the simulator sits above this library.
find_package(PNG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(diffbot_image STATIC src/png_io.cpp src/frame_pair_source.cpp)
target_include_directories(diffbot_image PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(diffbot_image PUBLIC PNG::PNG)
target_compile_features(diffbot_image PUBLIC cxx_std_20)
diffbot_host_warnings(diffbot_image)

add_library(diffbot_vision STATIC
  src/hsv.cpp
  src/colour_mask.cpp
  src/segmentation.cpp
  src/moore_trace.cpp
  src/shape.cpp
  src/centroid.cpp
  src/circle_detector.cpp
  src/stereo_match.cpp
  src/correspondence.cpp
  src/rigid_fit.cpp
  src/pose_conversion.cpp
  src/stereo_pipeline.cpp
  src/vision_node.cpp
  src/report_format.cpp)
# diffbot_protocol: the CAN reference sink (can_reference_sink.hpp), the node's output on the bus.
target_link_libraries(diffbot_vision PUBLIC diffbot_image diffbot_core diffbot_protocol diffbot_eigen
                                     PRIVATE nlohmann_json::nlohmann_json)
diffbot_host_warnings(diffbot_vision)

# Stereo calibration and rectification: the only part of the vision node that needs OpenCV (calib3d), kept in
# its own library so that the pipeline, the renderer and their tests do not link it.
# Debian's per-module packages (libopencv-calib3d-dev, libopencv-imgproc-dev) ship no OpenCVConfig.cmake (the
# libopencv-dev metapackage does): then the headers and libraries are found directly.
find_package(OpenCV QUIET COMPONENTS core imgproc calib3d)
if(NOT OpenCV_FOUND)
  find_path(OpenCV_INCLUDE_DIRS opencv2/calib3d.hpp PATH_SUFFIXES opencv4 REQUIRED)
  set(OpenCV_LIBS)
  foreach(m core imgproc calib3d)
    find_library(OpenCV_${m}_LIBRARY opencv_${m} REQUIRED)
    list(APPEND OpenCV_LIBS ${OpenCV_${m}_LIBRARY})
  endforeach()
endif()
add_library(diffbot_stereo_calibration STATIC src/stereo_calibration.cpp src/stereo_rectifier.cpp)
target_link_libraries(diffbot_stereo_calibration PUBLIC diffbot_vision ${OpenCV_LIBS})
target_include_directories(diffbot_stereo_calibration SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
diffbot_host_warnings(diffbot_stereo_calibration)

# Live capture (docs/vision.md, "Live capture"): V4L2 devices through raw ioctls, YUYV and MJPEG (libturbojpeg)
# to RGB, side-by-side split and the pairing of two cameras by driver time stamp.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
add_library(diffbot_vision_capture STATIC
  src/yuyv.cpp
  src/mjpeg.cpp
  src/side_by_side.cpp
  src/frame_pairer.cpp
  src/v4l2_capture.cpp
  src/live_capture.cpp
  src/live_pair_source.cpp)
target_link_libraries(diffbot_vision_capture PUBLIC diffbot_image PRIVATE PkgConfig::TURBOJPEG nlohmann_json::nlohmann_json
                      diffbot_linux_time)
diffbot_host_warnings(diffbot_vision_capture)

# The companion computer's program: its cameras or recorded pairs, references on the bus; its logic is
# host_tools/vision_node, shared with the simulation's diffbot-vision-sim. Links nothing of sim/.
add_executable(diffbot-vision app/vision_main.cpp)
target_link_libraries(diffbot-vision PRIVATE diffbot_vision_node CLI11::CLI11)
diffbot_host_warnings(diffbot-vision)

add_executable(diffbot-calibrate app/calibrate_main.cpp)
target_link_libraries(diffbot-calibrate PRIVATE diffbot_vision_node diffbot_stereo_calibration diffbot_vision_capture
                                                diffbot_linux_time CLI11::CLI11
                                                nlohmann_json::nlohmann_json)
diffbot_host_warnings(diffbot-calibrate)
