add_library(diffbot_hal INTERFACE)
target_include_directories(diffbot_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(diffbot_hal INTERFACE cxx_std_20)

# The backends run on the host only: the virtual bus for the simulator and tests, SocketCAN for Linux.
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(candump)
  add_subdirectory(virtual_can)
  add_subdirectory(socketcan)
endif()
