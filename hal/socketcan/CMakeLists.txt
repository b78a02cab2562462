# Linux backends of the HAL (host only): the SocketCAN bus, CLOCK_MONOTONIC clock, timerfd periodic release
# and the SIGINT/SIGTERM stop flag.
add_library(diffbot_linux_time STATIC src/timerfd_periodic.cpp src/stop_signal.cpp)
target_include_directories(diffbot_linux_time PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(diffbot_linux_time PUBLIC diffbot_hal)
diffbot_firmware_warnings(diffbot_linux_time)

add_library(diffbot_socketcan STATIC src/socketcan_bus.cpp src/socketcan_error.cpp src/socketcan_netlink.cpp)
target_include_directories(diffbot_socketcan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(diffbot_socketcan PUBLIC diffbot_hal diffbot_linux_time)
diffbot_firmware_warnings(diffbot_socketcan)

# Bench tool: what the robot's Linux binaries see on an interface (open error, state, frames, counters).
add_executable(diffbot-can-probe tools/can_probe_main.cpp)
target_link_libraries(diffbot-can-probe PRIVATE diffbot_socketcan diffbot_candump)
diffbot_host_warnings(diffbot-can-probe)
