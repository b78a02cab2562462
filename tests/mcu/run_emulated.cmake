# Runs the emulated Cortex-M4F image under QEMU and keeps its semihosting output for the comparison test.
#   cmake -DQEMU=<qemu-system-arm> -DIMAGE=<diffbot-emulated.elf> -DOUTPUT=<file> [-DTIMEOUT=<s>] -P run_emulated.cmake
if(NOT IMAGE OR NOT EXISTS "${IMAGE}")
  message(FATAL_ERROR "emulated image '${IMAGE}' is missing. The host build makes it (a nested Cortex-M4F "
                      "build in cortex-m4f/ of the host build tree); build first:\n"
                      "  cmake --build --preset host")
endif()
if(NOT QEMU OR NOT EXISTS "${QEMU}")
  message(FATAL_ERROR "qemu-system-arm not found (Debian package qemu-system-arm)")
endif()
if(NOT TIMEOUT)
  set(TIMEOUT 240)
endif()
execute_process(
  COMMAND ${QEMU} -M mps2-an386 -nographic -semihosting-config enable=on,target=native -kernel ${IMAGE}
  INPUT_FILE /dev/null
  TIMEOUT ${TIMEOUT}
  RESULT_VARIABLE status
  OUTPUT_VARIABLE output
  ERROR_VARIABLE errors)
file(WRITE "${OUTPUT}" "${output}${errors}")
if(NOT status STREQUAL "0")
  message(FATAL_ERROR "emulated run failed: QEMU status '${status}' (2 = configuration refused, 3 = CPU fault, "
                      "4 = panic, a message = timeout after ${TIMEOUT} s). Output:\n${output}${errors}")
endif()
message(STATUS "emulated run finished; output in ${OUTPUT}")
