diffbot_add_gtest(app_tests
  SOURCES supervisor_test.cpp odometry_test.cpp control_task_test.cpp board_loop_test.cpp vesc_drives_test.cpp
          divergence_test.cpp
  LIBS diffbot_app diffbot_virtual_can diffbot_board_common)

# Replaces the global allocation functions, so it is a binary of its own.
diffbot_add_gtest(app_allocation_tests
  SOURCES control_task_allocation_test.cpp
  LIBS diffbot_app diffbot_virtual_can diffbot_sim diffbot_alloc_counter)
if(TARGET app_allocation_tests)
  # The emulated MCU's rig, with the build's robot profile as on the image.
  target_sources(app_allocation_tests PRIVATE ${PROJECT_SOURCE_DIR}/sim/emulated_mcu/rig_profile.cpp)
  target_include_directories(app_allocation_tests PRIVATE ${PROJECT_SOURCE_DIR}/sim/emulated_mcu)
  target_link_libraries(app_allocation_tests PRIVATE diffbot_build_profile)
endif()
