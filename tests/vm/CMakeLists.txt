# Tests on a real kernel CAN stack and video path: Debian's stock kernel under QEMU (run_vm_test.sh). Label `vm`.
#   vm.socketcan  the SocketCAN backend: a statically linked GoogleTest program on vcan interfaces
#   vm.harness    run_vm_test.sh itself
#   vm.robot      the robot as three processes (diffbot-drive-emu, diffbot-vision, diffbot-fw) on vcan0
#   vm.robot_sync the same on their timers in the SYNC cycle, the drive's clock 0.5 % fast
#   vm.robot_vesc the same with two emulated VESCs as the drives (diffbot-fw --drive vesc, docs/drives.md)
#   vm.vivid      live V4L2 capture: diffbot-vision on Debian's vivid virtual video driver (docs/vision.md)
# Also, without a VM: the host-side parts of the robot's processes (bench_nodes_* unit tests) and their
# command lines where the host kernel can answer (no CAN support, permission denied).
# The VM tests are skipped under the sanitizers (no static link) and where QEMU or busybox-static are missing.
if(NOT DIFFBOT_BUILD_TESTS)
  return()
endif()

# socket(PF_CAN) refused by seccomp, as a security policy would: the permission-denied case.
add_executable(deny_can_socket deny_can_socket.cpp)
if(NOT DIFFBOT_SANITIZE)
  target_link_options(deny_can_socket PRIVATE -static)
endif()
diffbot_host_warnings(deny_can_socket)

diffbot_add_gtest(bench_nodes_tests SOURCES lockstep_test.cpp sim_time_test.cpp node_cli_test.cpp
                  LIBS diffbot_bench_nodes diffbot_sim_lockstep)
add_test(NAME bench_nodes_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/node_cli_test.sh $<TARGET_FILE_DIR:diffbot-fw>)
set_tests_properties(bench_nodes_cli PROPERTIES LABELS "unit;cli" TIMEOUT 60)

if(DIFFBOT_SANITIZE)
  return()
endif()
find_program(DIFFBOT_QEMU_X86 qemu-system-x86_64)
find_program(DIFFBOT_BUSYBOX busybox)
if(NOT DIFFBOT_QEMU_X86 OR NOT DIFFBOT_BUSYBOX)
  message(STATUS "tests/vm: qemu-system-x86_64 or busybox not found, VM tests not registered")
  return()
endif()

add_executable(guest_socketcan_test guest_socketcan_test.cpp)
target_link_libraries(guest_socketcan_test PRIVATE diffbot_socketcan GTest::gtest GTest::gtest_main)
target_link_options(guest_socketcan_test PRIVATE -static)
diffbot_host_warnings(guest_socketcan_test)

add_test(NAME vm.socketcan
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/socketcan_vm_test.sh $<TARGET_FILE:guest_socketcan_test>
                 --bin $<TARGET_FILE:diffbot-can-probe> --cache ${PROJECT_SOURCE_DIR}/build/vm-cache --timeout 150)
# One QEMU at a time: the machines have two cores.
set_tests_properties(vm.socketcan PROPERTIES LABELS "vm" TIMEOUT 240 RESOURCE_LOCK qemu)

add_test(NAME vm.harness COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/harness_selftest.sh)
set_tests_properties(vm.harness PROPERTIES LABELS "vm" TIMEOUT 240 RESOURCE_LOCK qemu
                     ENVIRONMENT "DIFFBOT_VM_CACHE=${PROJECT_SOURCE_DIR}/build/vm-cache")

# The robot on vcan0 in lock-step (about 2 minutes on the emulated CPU; the guest is stopped at 200 s).
add_test(NAME vm.robot
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robot_vm_test.sh $<TARGET_FILE_DIR:diffbot-fw>
                 --cache ${PROJECT_SOURCE_DIR}/build/vm-cache --timeout 200)
set_tests_properties(vm.robot PROPERTIES LABELS "vm" TIMEOUT 300 RESOURCE_LOCK qemu)

# The robot on its timers in the SYNC cycle, the drive's clock 0.5 % fast (so the phase between the drive's
# steps and the controller's periods sweeps the whole period 15 times in the run): the TelemetryCycle windows
# are checked. A quarter of real time; about 2.5 minutes. Heartbeat intervals within 30 ms: the guest's
# scheduling under TCG, not the firmware.
add_test(NAME vm.robot_sync
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robot_vm_test.sh $<TARGET_FILE_DIR:diffbot-fw>
                 --mode realtime --scale 0.25 --drive-clock-rate 0.005 --check --heartbeat-jitter=0.03
                 --check --expect-sync=4 --cache ${PROJECT_SOURCE_DIR}/build/vm-cache --timeout 200)
set_tests_properties(vm.robot_sync PROPERTIES LABELS "vm" TIMEOUT 300 RESOURCE_LOCK qemu)

# The robot with VESC drives: diffbot-drive-emu --protocol vesc (500 Hz status on its own timer, 0.5 % fast)
# and diffbot-fw --drive vesc, free-running; every frame decoded with diffbot.dbc or vesc.dbc, and the VESC
# frames cross-checked by candied on their own. A quarter of real time; about 2.5 minutes.
add_test(NAME vm.robot_vesc
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robot_vm_test.sh $<TARGET_FILE_DIR:diffbot-fw>
                 --mode realtime --scale 0.25 --drive-clock-rate 0.005 --drive vesc --check --heartbeat-jitter=0.03
                 --cache ${PROJECT_SOURCE_DIR}/build/vm-cache --timeout 200)
set_tests_properties(vm.robot_vesc PROPERTIES LABELS "vm" TIMEOUT 300 RESOURCE_LOCK qemu)

# Live capture on a real kernel video path: vivid's looped-back HDMI capture and output devices, fed a
# rendered pair by diffbot-v4l2-feed, captured by diffbot-vision (two cameras and one side-by-side device),
# and its clean errors (about 1.5 minutes). Exit 77 (skipped) where the VM cannot be set up.
add_test(NAME vm.vivid
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vivid_vm_test.sh $<TARGET_FILE_DIR:diffbot-vision>
                 --cache ${PROJECT_SOURCE_DIR}/build/vm-cache --timeout 150)
set_tests_properties(vm.vivid PROPERTIES LABELS "vm" TIMEOUT 180 RESOURCE_LOCK qemu SKIP_RETURN_CODE 77)
