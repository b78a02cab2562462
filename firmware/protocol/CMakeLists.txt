# The CAN protocol: CRC-8, E2E alive counter and checker, message pack/unpack. Firmware rules: no heap, no
# exceptions, no RTTI, no I/O; builds for the host and for arm-none-eabi with the strict warning set.
add_library(diffbot_protocol STATIC
  src/e2e.cpp
  src/messages.cpp
  src/vesc.cpp)
target_include_directories(diffbot_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(diffbot_protocol PUBLIC diffbot_hal)
target_compile_features(diffbot_protocol PUBLIC cxx_std_20)
target_compile_options(diffbot_protocol PRIVATE -fno-exceptions -fno-rtti)
diffbot_firmware_warnings(diffbot_protocol)

# Coverage instrumentation for the libFuzzer targets in tests/fuzz.
if(DIFFBOT_BUILD_FUZZERS)
  target_compile_options(diffbot_protocol PRIVATE -fsanitize=fuzzer-no-link)
endif()

# The DBC: single source of truth for every frame; host tools and tests find it here.
set(DIFFBOT_PROTOCOL_DBC ${CMAKE_CURRENT_SOURCE_DIR}/diffbot.dbc CACHE INTERNAL "diffbot CAN database")
# The VESC motor controllers' frames (the vesc.hpp codec), for the same tools and tests.
set(DIFFBOT_VESC_DBC ${CMAKE_CURRENT_SOURCE_DIR}/vesc.dbc CACHE INTERNAL "VESC CAN database")
