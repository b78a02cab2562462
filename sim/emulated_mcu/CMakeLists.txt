# The emulated Cortex-M4F closed loop, a test rig: the firmware's control task in float32 with the software
# plant of model (1) as its drives (paper_rig.hpp), on QEMU's mps2-an386. Optimised for speed like the board
# image's control code (DIFFBOT_IMAGE_OPTIMIZATION), so the instruction counts are those the board would run.
set(_rig_includes ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/sim)
set(_rig_libs diffbot_app diffbot_build_profile diffbot_board_mps2_an386 diffbot_board_runtime)

add_executable(diffbot-emulated main.cpp rig_profile.cpp)
target_include_directories(diffbot-emulated PRIVATE ${_rig_includes})
target_link_libraries(diffbot-emulated PRIVATE ${_rig_libs})
target_compile_options(diffbot-emulated PRIVATE ${DIFFBOT_IMAGE_OPTIMIZATION})
diffbot_firmware_warnings(diffbot-emulated)
diffbot_add_image(diffbot-emulated LINKER_SCRIPT ${DIFFBOT_MPS2_AN386_LINKER_SCRIPT})

# Profiling image (not part of any test): libm calls per controller step and their cost, through --wrap.
add_executable(diffbot-emulated-profile profile_main.cpp libm_counters.cpp rig_profile.cpp)
target_include_directories(diffbot-emulated-profile PRIVATE ${_rig_includes})
target_link_libraries(diffbot-emulated-profile PRIVATE ${_rig_libs})
target_compile_options(diffbot-emulated-profile PRIVATE ${DIFFBOT_IMAGE_OPTIMIZATION} -fmath-errno)
target_link_options(diffbot-emulated-profile PRIVATE
  -Wl,--wrap=expf,--wrap=sinf,--wrap=cosf,--wrap=sincosf,--wrap=remainderf,--wrap=sqrtf)
diffbot_firmware_warnings(diffbot-emulated-profile)
diffbot_add_image(diffbot-emulated-profile LINKER_SCRIPT ${DIFFBOT_MPS2_AN386_LINKER_SCRIPT})
