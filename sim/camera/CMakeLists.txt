# The synthetic stereo camera and its glue to the vision pipeline (camera_bridge: the PipelineConfig that
# matches a camera). The simulator sits above the vision library, so the glue lives here, not there.
add_library(diffbot_camera STATIC stereo_camera.cpp row_output.cpp camera_bridge.cpp lens.cpp lens_stage.cpp
            chessboard.cpp)
target_include_directories(diffbot_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(diffbot_camera PUBLIC diffbot_vision diffbot_image diffbot_eigen)
target_compile_features(diffbot_camera PUBLIC cxx_std_20)
# No fused multiply-add: the vectorised row kernels (AVX2 and AVX-512 imply FMA) must round exactly as the
# portable loop does, so that every CPU renders the same bytes.
target_compile_options(diffbot_camera PRIVATE -ffp-contract=off -fno-math-errno)
diffbot_host_warnings(diffbot_camera)
