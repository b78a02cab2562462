# Reading the project's YAML files (scenarios, campaigns, robot profiles) under one set of rules. Host only.
find_package(yaml-cpp REQUIRED)
add_library(diffbot_yaml_file STATIC src/yaml_file.cpp)
target_include_directories(diffbot_yaml_file PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(diffbot_yaml_file PUBLIC yaml-cpp)
target_compile_features(diffbot_yaml_file PUBLIC cxx_std_20)
diffbot_host_warnings(diffbot_yaml_file)

# Robot profiles (docs/robot_profile.md): the YAML form of core::RobotProfile.
add_library(diffbot_robot_profile STATIC src/robot_profile_file.cpp)
target_include_directories(diffbot_robot_profile PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(diffbot_robot_profile PUBLIC diffbot_yaml_file diffbot_core)
diffbot_host_warnings(diffbot_robot_profile)
