# The robot's Linux processes on SocketCAN (docs/bench.md): diffbot-fw (the firmware control task as the
# board runs it) and the code the robot's processes share (bus options, time base, periodic loop, the
# firmware task's runner). The simulation's programs (diffbot-fw-sim, diffbot-drive-emu,
# diffbot-vision-sim) drive the same libraries from sim/app.
find_package(CLI11 REQUIRED)

add_library(diffbot_bench_nodes STATIC src/node_cli.cpp src/sim_time.cpp src/fw_node.cpp)
target_include_directories(diffbot_bench_nodes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(diffbot_bench_nodes PUBLIC diffbot_socketcan diffbot_protocol diffbot_core diffbot_app
                                          diffbot_board_common diffbot_eigen CLI11::CLI11)
diffbot_host_warnings(diffbot_bench_nodes)

add_executable(diffbot-fw app/fw_main.cpp)
target_link_libraries(diffbot-fw PRIVATE diffbot_bench_nodes diffbot_robot_profile diffbot_build_profile)
diffbot_host_warnings(diffbot-fw)
