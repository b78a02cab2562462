# Board support of QEMU's mps2-an386 (Cortex-M4F), the target of the emulated closed-loop images
# (sim/emulated_mcu): vector table and fault reporting, the semihosting console and exit, the linker script.
add_library(diffbot_board_mps2_an386 OBJECT startup.cpp semihosting.cpp)
target_include_directories(diffbot_board_mps2_an386 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(diffbot_board_mps2_an386 PUBLIC diffbot_board_common)
target_compile_options(diffbot_board_mps2_an386 PRIVATE ${DIFFBOT_IMAGE_OPTIMIZATION})
diffbot_firmware_warnings(diffbot_board_mps2_an386)
set(DIFFBOT_MPS2_AN386_LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld
    CACHE INTERNAL "linker script of the mps2-an386 images")
