find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(camera)

# The header-only part the emulated MCU builds too: the plant of model (1) and its drive, the ideal bus, the
# CAN nodes and the robot loop around the firmware task.
add_library(diffbot_sim_headers INTERFACE)
target_include_directories(diffbot_sim_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(diffbot_sim_headers INTERFACE diffbot_core diffbot_app diffbot_board_common)

add_library(diffbot_sim STATIC
  plant/plant.cpp
  runner/run.cpp
  runner/run_virtual_bus.cpp
  nodes/vision_references.cpp
  scenario/controller_dispatch.cpp
  runner/ablation.cpp
  runner/table1.cpp
  runner/timing_sweep.cpp
  runner/campaign.cpp
  runner/zoo.cpp
  runner/metrics.cpp
  runner/report.cpp
  scenario/scenario_keys.cpp
  scenario/robot_profiles.cpp)
target_link_libraries(diffbot_sim PUBLIC diffbot_sim_headers diffbot_virtual_can diffbot_camera
                                  nlohmann_json::nlohmann_json diffbot_robot_profile
                                  PRIVATE yaml-cpp diffbot_yaml_file)
diffbot_host_warnings(diffbot_sim)

add_executable(diffbot-sim app/diffbot_sim.cpp)
target_link_libraries(diffbot-sim PRIVATE diffbot_sim CLI11::CLI11)
target_compile_definitions(diffbot-sim PRIVATE DIFFBOT_PLOT_DIR="${PROJECT_SOURCE_DIR}/host_tools/plot")
diffbot_host_warnings(diffbot-sim)

# The simulation's other programs: the motor driver emulator on SocketCAN (docs/bench.md), the firmware task
# on a scenario (diffbot-fw-sim), the vision node on
# rendered pairs, the V4L2 feeder of
# rendered pairs (vivid's loop-back, tests/vm/vivid_vm_test.sh) and the chessboard pairs of a distorted rig
# for diffbot-calibrate (docs/vision.md). What runs on the robot or the companion computer links none of sim/.
# Lock-step and the true pose on SocketCAN (sim/lockstep): the simulated time of the bench processes.
add_library(diffbot_sim_lockstep STATIC lockstep/lockstep.cpp)
target_include_directories(diffbot_sim_lockstep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(diffbot_sim_lockstep PUBLIC diffbot_socketcan diffbot_protocol diffbot_core diffbot_eigen)
diffbot_host_warnings(diffbot_sim_lockstep)

add_executable(diffbot-drive-emu app/drive_emu_main.cpp)
target_link_libraries(diffbot-drive-emu PRIVATE diffbot_bench_nodes diffbot_sim diffbot_sim_lockstep)
diffbot_host_warnings(diffbot-drive-emu)

add_executable(diffbot-v4l2-feed app/v4l2_feed_main.cpp)
target_link_libraries(diffbot-v4l2-feed PRIVATE diffbot_vision_capture diffbot_camera diffbot_linux_time CLI11::CLI11)
diffbot_host_warnings(diffbot-v4l2-feed)

# The shipped vision node (host_tools/vision_node) on rendered pairs.
add_executable(diffbot-vision-sim app/vision_sim_main.cpp)
target_link_libraries(diffbot-vision-sim PRIVATE diffbot_vision_node diffbot_camera diffbot_sim_lockstep
                                         CLI11::CLI11)
diffbot_host_warnings(diffbot-vision-sim)

# diffbot-fw's task runner configured from a scenario, in slow motion or lock-step.
add_executable(diffbot-fw-sim app/fw_sim_main.cpp)
target_link_libraries(diffbot-fw-sim PRIVATE diffbot_bench_nodes diffbot_sim diffbot_sim_lockstep)
diffbot_host_warnings(diffbot-fw-sim)

add_executable(diffbot-render-chessboards app/render_chessboards_main.cpp)
target_link_libraries(diffbot-render-chessboards PRIVATE diffbot_camera diffbot_vision_node CLI11::CLI11
                                                 nlohmann_json::nlohmann_json)
diffbot_host_warnings(diffbot-render-chessboards)
