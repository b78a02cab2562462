# CAN bench tools: a DBC reader, a DBC-driven frame decoder, diffbot-candecode and diffbot-canframe. Host only.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# The DBC reader (also used by the protocol tests to check the encoders against the DBC).
add_library(diffbot_dbc STATIC dbc.cpp)
target_include_directories(diffbot_dbc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(diffbot_dbc PUBLIC cxx_std_20)
diffbot_host_warnings(diffbot_dbc)

add_library(diffbot_canbench STATIC frame_decoder.cpp)
target_include_directories(diffbot_canbench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(diffbot_canbench PUBLIC diffbot_dbc diffbot_protocol diffbot_hal diffbot_candump nlohmann_json::nlohmann_json)
diffbot_host_warnings(diffbot_canbench)

if(DIFFBOT_BUILD_FUZZERS)
  target_compile_options(diffbot_dbc PRIVATE -fsanitize=fuzzer-no-link)
  target_compile_options(diffbot_canbench PRIVATE -fsanitize=fuzzer-no-link)
endif()

add_executable(diffbot-candecode candecode_main.cpp)
target_link_libraries(diffbot-candecode PRIVATE diffbot_canbench CLI11::CLI11)
target_compile_definitions(diffbot-candecode PRIVATE DIFFBOT_DEFAULT_DBC="${DIFFBOT_PROTOCOL_DBC}"
                                                     DIFFBOT_DEFAULT_VESC_DBC="${DIFFBOT_VESC_DBC}")
diffbot_host_warnings(diffbot-candecode)

add_executable(diffbot-canframe canframe_main.cpp)
target_link_libraries(diffbot-canframe PRIVATE diffbot_canbench CLI11::CLI11)
diffbot_host_warnings(diffbot-canframe)
