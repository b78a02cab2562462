# The companion vision node's program logic: the command line both diffbot-vision and the simulation's
# diffbot-vision-sim take, the pipeline built from it, and the runs over a frame source (offline, on a CAN
# bus, on live V4L2 pairs); and what every vision program shares around its main (program.hpp). Above the vision, calibration, capture and bench-node libraries; nothing of sim/.
find_package(CLI11 CONFIG REQUIRED)
add_library(diffbot_vision_node STATIC src/program.cpp src/node_options.cpp src/frame_source.cpp src/node_run.cpp
            src/live_run.cpp)
target_include_directories(diffbot_vision_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(diffbot_vision_node PUBLIC diffbot_vision diffbot_stereo_calibration diffbot_vision_capture
                                          diffbot_bench_nodes CLI11::CLI11)
diffbot_host_warnings(diffbot_vision_node)
