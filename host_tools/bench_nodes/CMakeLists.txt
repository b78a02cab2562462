# The robot as Linux processes on SocketCAN (docs/bench.md): diffbot-fw (the firmware control task),
# diffbot-drive-emu (the motor driver emulator with the plant of model (1)), and the code they share with
# diffbot-vision --can (bus options, time base, periodic loop, SimTruthPose).
find_package(CLI11 REQUIRED)

add_library(diffbot_bench_nodes STATIC src/node_cli.cpp src/sim_time.cpp src/lockstep.cpp)
target_include_directories(diffbot_bench_nodes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(diffbot_bench_nodes PUBLIC diffbot_socketcan diffbot_protocol diffbot_core diffbot_eigen
                                          CLI11::CLI11)
diffbot_host_warnings(diffbot_bench_nodes)

add_executable(diffbot-fw app/fw_main.cpp)
target_link_libraries(diffbot-fw PRIVATE diffbot_bench_nodes diffbot_board_common diffbot_sim)
diffbot_host_warnings(diffbot-fw)
