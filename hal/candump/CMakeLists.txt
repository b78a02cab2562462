# The candump -L log format, written and read in one place (host only): the virtual bus's log, the bench
# tools' readers, diffbot-can-probe's listing.
add_library(diffbot_candump STATIC src/candump.cpp)
target_include_directories(diffbot_candump PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(diffbot_candump PUBLIC diffbot_hal)
diffbot_host_warnings(diffbot_candump)
if(DIFFBOT_BUILD_FUZZERS)
  target_compile_options(diffbot_candump PRIVATE -fsanitize=fuzzer-no-link)
endif()
