find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(camera)

add_library(diffbot_sim STATIC
  plant/plant.cpp
  runner/closed_loop.cpp
  runner/bus_loop.cpp
  runner/vision_references.cpp
  runner/controller_dispatch.cpp
  runner/table1.cpp
  runner/campaign.cpp
  runner/metrics.cpp
  runner/report.cpp
  scenario/scenario_keys.cpp)
target_include_directories(diffbot_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(diffbot_sim PUBLIC diffbot_core diffbot_app diffbot_virtual_can diffbot_camera
                                  nlohmann_json::nlohmann_json
                                  PRIVATE yaml-cpp)
diffbot_host_warnings(diffbot_sim)

add_executable(diffbot-sim app/diffbot_sim.cpp)
target_link_libraries(diffbot-sim PRIVATE diffbot_sim CLI11::CLI11)
target_compile_definitions(diffbot-sim PRIVATE DIFFBOT_PLOT_DIR="${PROJECT_SOURCE_DIR}/host_tools/plot")
diffbot_host_warnings(diffbot-sim)
