# In-process virtual CAN bus (host only): simulator and tests.
add_library(diffbot_virtual_can STATIC src/virtual_can.cpp)
target_include_directories(diffbot_virtual_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(diffbot_virtual_can PUBLIC diffbot_hal PRIVATE diffbot_candump)
diffbot_host_warnings(diffbot_virtual_can)
