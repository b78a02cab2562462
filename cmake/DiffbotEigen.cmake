# Eigen is header-only; the cross build uses the same Debian headers as the host build.
find_path(DIFFBOT_EIGEN_INCLUDE_DIR NAMES Eigen/Core
          PATHS /usr/include/eigen3 /usr/local/include/eigen3
          NO_CMAKE_FIND_ROOT_PATH REQUIRED)
add_library(diffbot_eigen INTERFACE)
target_include_directories(diffbot_eigen SYSTEM INTERFACE ${DIFFBOT_EIGEN_INCLUDE_DIR})
# Fixed-size code only: any dynamic allocation inside Eigen is a bug in firmware code.
target_compile_definitions(diffbot_eigen INTERFACE EIGEN_MPL2_ONLY EIGEN_DONT_PARALLELIZE)
