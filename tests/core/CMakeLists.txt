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
