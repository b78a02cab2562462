# SocketCAN backend and Linux timing, on a host kernel with or without CAN support. The real-kernel
# counterpart (vcan0 under QEMU) is tests/vm.
diffbot_add_gtest(socketcan_error_test SOURCES socketcan_error_test.cpp LIBS diffbot_socketcan)
diffbot_add_gtest(socketcan_frames_test SOURCES socketcan_frames_test.cpp LIBS diffbot_socketcan)
diffbot_add_gtest(can_error_frames_test SOURCES can_error_frames_test.cpp LIBS diffbot_socketcan)
diffbot_add_gtest(rx_timestamp_test SOURCES rx_timestamp_test.cpp LIBS diffbot_socketcan)
diffbot_add_gtest(socketcan_bus_test SOURCES socketcan_bus_test.cpp LIBS diffbot_socketcan)
diffbot_add_gtest(linux_clock_test SOURCES linux_clock_test.cpp LIBS diffbot_linux_time)
diffbot_add_gtest(timerfd_periodic_test SOURCES timerfd_periodic_test.cpp LIBS diffbot_linux_time)
diffbot_add_gtest(stop_signal_test SOURCES stop_signal_test.cpp LIBS diffbot_linux_time)
diffbot_add_gtest(socketcan_netlink_test SOURCES socketcan_netlink_test.cpp LIBS diffbot_socketcan)
