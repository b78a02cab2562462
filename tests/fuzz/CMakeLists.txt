# libFuzzer targets (clang only): one per message decoder, one for the VESC decoders, the E2E checker, and the bench tools' candump and DBC
# readers. Built only with DIFFBOT_BUILD_FUZZERS=ON (`cmake --preset fuzz`); run them with run_smoke.sh.
if(NOT DIFFBOT_BUILD_FUZZERS)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DIFFBOT_BUILD_FUZZERS needs clang (libFuzzer); use `cmake --preset fuzz`")
endif()

# `fuzz_all` builds every fuzz target and nothing else (run_smoke.sh builds only it).
add_custom_target(fuzz_all)

function(diffbot_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;DEFINES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  add_dependencies(fuzz_all ${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE ${ARG_DEFINES} DIFFBOT_PROTOCOL_DBC_PATH="${DIFFBOT_PROTOCOL_DBC}")
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  diffbot_host_warnings(${name})
endfunction()

# name:struct:kind, one decoder each (the feedback decoder covers both wheels).
set(_decoders
    command:Command:kCommand
    motor_command:MotorCommand:kMotorCommand
    motor_feedback:MotorFeedback:kMotorFeedbackRight
    reference:Reference:kReference
    reference_pose:ReferencePose:kReferencePose
    heartbeat:Heartbeat:kHeartbeat
    telemetry_pose:TelemetryPose:kTelemetryPose
    telemetry_tracking:TelemetryTracking:kTelemetryTracking
    telemetry_ident_pose:TelemetryIdentPose:kTelemetryIdentPose
    telemetry_ident_drive:TelemetryIdentDrive:kTelemetryIdentDrive
    telemetry_clf:TelemetryClf:kTelemetryClf
    sim_truth_pose:SimTruthPose:kSimTruthPose
    sync:Sync:kSync
    telemetry_cycle:TelemetryCycle:kTelemetryCycle)
foreach(entry ${_decoders})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 message)
  list(GET parts 2 kind)
  diffbot_add_fuzzer(fuzz_decode_${name} SOURCES fuzz_decode.cpp LIBS diffbot_protocol
                     DEFINES DIFFBOT_FUZZ_MESSAGE=${message} DIFFBOT_FUZZ_KIND=${kind})
endforeach()

# The five VESC decoders in one target (each input is offered to all of them).
diffbot_add_fuzzer(fuzz_decode_vesc SOURCES fuzz_decode_vesc.cpp LIBS diffbot_protocol)
diffbot_add_fuzzer(fuzz_e2e SOURCES fuzz_e2e.cpp LIBS diffbot_protocol)
diffbot_add_fuzzer(fuzz_candump SOURCES fuzz_candump.cpp LIBS diffbot_canbench)
diffbot_add_fuzzer(fuzz_dbc SOURCES fuzz_dbc.cpp LIBS diffbot_dbc)

# Seed corpora from valid frames (a plain program, not a fuzzer).
add_executable(fuzz_make_seeds make_seeds.cpp ${CMAKE_SOURCE_DIR}/tests/protocol/message_table.cpp)
target_include_directories(fuzz_make_seeds PRIVATE ${CMAKE_SOURCE_DIR}/tests/protocol)
target_link_libraries(fuzz_make_seeds PRIVATE diffbot_protocol diffbot_canbench)
target_compile_definitions(fuzz_make_seeds PRIVATE DIFFBOT_PROTOCOL_DBC_PATH="${DIFFBOT_PROTOCOL_DBC}"
                                                  DIFFBOT_VESC_DBC_PATH="${DIFFBOT_VESC_DBC}")
diffbot_host_warnings(fuzz_make_seeds)
