# Test helpers shared by several suites.
add_library(diffbot_alloc_counter STATIC alloc_counter.cpp)
target_include_directories(diffbot_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
diffbot_host_warnings(diffbot_alloc_counter)

# can-utils' log2long as the oracle of the candump -L logs the project writes.
add_library(diffbot_log2long STATIC log2long.cpp)
target_include_directories(diffbot_log2long PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(diffbot_log2long PUBLIC diffbot_hal)
diffbot_host_warnings(diffbot_log2long)
