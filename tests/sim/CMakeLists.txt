diffbot_add_gtest(sim_tests
  SOURCES
    plant_test.cpp
    run_stats_test.cpp
    scenario_keys_test.cpp
    robot_profile_test.cpp
  LIBS diffbot_sim)

# Whole closed-loop runs of the paper scenario against the tracking and smoothness bars.
diffbot_add_gtest(closed_loop_tests
  SOURCES closed_loop_test.cpp
  LIBS diffbot_sim
  LABELS closed_loop)
if(TARGET sim_tests)
  target_compile_definitions(sim_tests PRIVATE DIFFBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The firmware task, the driver emulator and the reference source over the virtual bus.
diffbot_add_gtest(bus_loop_tests
  SOURCES bus_loop_test.cpp vesc_bus_test.cpp canlog_interop_test.cpp
  LIBS diffbot_sim diffbot_log2long diffbot_candump
  LABELS closed_loop bus)

# References from the rendered stereo camera and the vision pipeline.
diffbot_add_gtest(vision_loop_tests
  SOURCES vision_loop_test.cpp
  LIBS diffbot_sim
  LABELS closed_loop vision slow)

# Table 1 for every controller and the robustness campaign (runner/table1.*, runner/campaign.*).
diffbot_add_gtest(table1_tests
  SOURCES table1_test.cpp
  LIBS diffbot_sim
  LABELS closed_loop table1)
diffbot_add_gtest(campaign_tests
  SOURCES campaign_test.cpp zoo_test.cpp
  LIBS diffbot_sim
  LABELS closed_loop campaign)
if(TARGET campaign_tests)
  target_compile_definitions(campaign_tests PRIVATE DIFFBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # CI's campaign: ten runs per controller of the shipped file, its outputs and the distributions plot.
  find_program(DIFFBOT_SYSTEM_PYTHON /usr/bin/python3 NO_DEFAULT_PATH)
  set(_campaign_out ${CMAKE_CURRENT_BINARY_DIR}/campaign_ci)
  add_test(NAME campaign_ci_ten_runs
           COMMAND ${CMAKE_COMMAND} -E env
                   sh -c "$<TARGET_FILE:diffbot-sim> --campaign ${PROJECT_SOURCE_DIR}/sim/scenarios/campaign.yaml --runs 10 --csv ${_campaign_out}.csv --json ${_campaign_out}.json && ${DIFFBOT_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/host_tools/plot/campaign_plot.py ${_campaign_out}.csv ${_campaign_out}.png")
  set_tests_properties(campaign_ci_ten_runs PROPERTIES LABELS "unit;closed_loop;campaign" TIMEOUT 300)
endif()

# diffbot-sim's bad inputs and run outcomes, as a user meets them.
add_test(NAME sim.cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sim_cli_test.sh $<TARGET_FILE:diffbot-sim>
                 ${PROJECT_SOURCE_DIR}/sim/scenarios/campaign.yaml ${CMAKE_CURRENT_BINARY_DIR}/sim_cli)
set_tests_properties(sim.cli PROPERTIES LABELS "unit;cli" TIMEOUT 120)
