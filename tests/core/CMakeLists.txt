diffbot_add_gtest(core_tests
  SOURCES
    ekf_test.cpp
    rhonn_test.cpp
    discretize_test.cpp
    block_control_test.cpp
    inverse_optimal_test.cpp
    reference_test.cpp
    planner_test.cpp
    pose_planner_test.cpp
    ionc_test.cpp
  LIBS diffbot_core diffbot_sim_headers)

# Replaces the global allocation functions, so it is a binary of its own.
diffbot_add_gtest(core_allocation_tests SOURCES ionc_allocation_test.cpp LIBS diffbot_core diffbot_alloc_counter)

# The board's build-time profile (firmware/CMakeLists.txt, DIFFBOT_ROBOT) generated from every shipped profile,
# against the host's YAML reader; in core_tests (no binary of its own).
if(TARGET core_tests)
  set(_shipped_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
  foreach(stem paper small_indoor mid_9kg heavy_100kg geometry_only)
    diffbot_robot_profile_header(${PROJECT_SOURCE_DIR}/firmware/profiles/${stem}.yaml
                                 ${_shipped_dir}/diffbot/robot/shipped/${stem}.hpp diffbot::robot::shipped::${stem})
  endforeach()
  target_sources(core_tests PRIVATE build_profile_test.cpp profile_block_test.cpp)
  target_include_directories(core_tests PRIVATE ${_shipped_dir})
  target_link_libraries(core_tests PRIVATE diffbot_app diffbot_robot_profile diffbot_virtual_can)
  target_compile_definitions(core_tests PRIVATE DIFFBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
