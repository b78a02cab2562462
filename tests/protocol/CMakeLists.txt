# Protocol tests: CRC, E2E, counters, message codecs, bit flips, the DBC against the encoders, the bench tools.
if(DIFFBOT_BUILD_BENCHMARKS)
  add_executable(bench_protocol bench_protocol.cpp)
  target_link_libraries(bench_protocol PRIVATE diffbot_protocol benchmark::benchmark)
  diffbot_host_warnings(bench_protocol)
endif()

if(NOT DIFFBOT_BUILD_TESTS)
  return()
endif()

# Signal-name view of every message, shared by the tests here and the fuzz seed generator.
add_library(diffbot_protocol_test_support STATIC message_table.cpp)
target_include_directories(diffbot_protocol_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(diffbot_protocol_test_support PUBLIC diffbot_protocol)
diffbot_host_warnings(diffbot_protocol_test_support)

diffbot_add_gtest(crc8_test SOURCES crc8_test.cpp LIBS diffbot_protocol)
diffbot_add_gtest(e2e_test SOURCES e2e_test.cpp LIBS diffbot_protocol)
diffbot_add_gtest(counters_test SOURCES counters_test.cpp LIBS diffbot_protocol)
diffbot_add_gtest(fixed_point_test SOURCES fixed_point_test.cpp LIBS diffbot_protocol)
diffbot_add_gtest(messages_test SOURCES messages_test.cpp LIBS diffbot_protocol_test_support)
# vesc_test.cpp (the VESC codec and vesc.dbc) shares this binary to keep link time down.
diffbot_add_gtest(dbc_agreement_test SOURCES dbc_agreement_test.cpp vesc_test.cpp
                  LIBS diffbot_protocol_test_support diffbot_dbc)
target_compile_definitions(dbc_agreement_test PRIVATE DIFFBOT_PROTOCOL_DBC_PATH="${DIFFBOT_PROTOCOL_DBC}"
                                                      DIFFBOT_VESC_DBC_PATH="${DIFFBOT_VESC_DBC}")

# The bench tools' libraries.
diffbot_add_gtest(dbc_test SOURCES dbc_test.cpp LIBS diffbot_dbc)
diffbot_add_gtest(candump_test SOURCES candump_test.cpp LIBS diffbot_canbench diffbot_log2long)
diffbot_add_gtest(frame_decoder_test SOURCES frame_decoder_test.cpp LIBS diffbot_canbench)
target_compile_definitions(frame_decoder_test PRIVATE DIFFBOT_PROTOCOL_DBC_PATH="${DIFFBOT_PROTOCOL_DBC}")

# The command-line tools end to end.
add_test(NAME protocol_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:diffbot-canframe>
                 $<TARGET_FILE:diffbot-candecode> ${DIFFBOT_PROTOCOL_DBC} ${CMAKE_CURRENT_SOURCE_DIR}/data
                 ${DIFFBOT_VESC_DBC})
set_tests_properties(protocol_cli PROPERTIES LABELS "unit;cli")
