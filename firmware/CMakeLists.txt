add_subdirectory(core)

# The robot the images are built for (docs/firmware.md): its profile as constants in a generated header,
# diffbot/robot/build_profile.hpp (diffbot::robot::kProfile), for the board image and the emulated rig.
set(DIFFBOT_ROBOT ${PROJECT_SOURCE_DIR}/firmware/profiles/paper.yaml CACHE FILEPATH
    "Robot profile YAML the firmware images are built for (relative paths: to the source tree)")
if(DIFFBOT_ROBOT STREQUAL "")
  message(FATAL_ERROR "DIFFBOT_ROBOT is empty: name a robot profile YAML (firmware/profiles/paper.yaml is the default)")
endif()
get_filename_component(DIFFBOT_ROBOT_FILE "${DIFFBOT_ROBOT}" ABSOLUTE BASE_DIR ${PROJECT_SOURCE_DIR})
include(DiffbotRobotProfile)
set(DIFFBOT_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/generated/include)
diffbot_robot_profile_header(${DIFFBOT_ROBOT_FILE} ${DIFFBOT_GENERATED_INCLUDE_DIR}/diffbot/robot/build_profile.hpp
                             diffbot::robot)
add_library(diffbot_build_profile INTERFACE)
target_include_directories(diffbot_build_profile INTERFACE ${DIFFBOT_GENERATED_INCLUDE_DIR})
target_link_libraries(diffbot_build_profile INTERFACE diffbot_core)
add_subdirectory(protocol)
add_subdirectory(app)
add_subdirectory(board)
