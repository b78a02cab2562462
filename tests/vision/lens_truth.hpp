#pragma once
// The stereo calibration of a rendered rig from its known lens and extrinsics (OpenCV's conventions: the
// principal point half a pixel less than the renderer's, X2 = R X1 + T).
#include <vector>

#include "camera/lens.hpp"
#include "camera/stereo_camera.hpp"
#include "diffbot/vision/stereo_calibration.hpp"

namespace diffbot::vision {

inline StereoCalibration true_calibration(const sim::StereoCameraConfig& rig) {
  StereoCalibration c;
  c.width = rig.width;
  c.height = rig.height;
  c.K1 << rig.focal_px, 0.0, rig.cx - 0.5, 0.0, rig.focal_px, rig.cy - 0.5, 0.0, 0.0, 1.0;
  c.K2 = c.K1;
  const auto d = [](const sim::LensDistortion& x) {
    return std::vector<double>{x.k1, x.k2, x.p1, x.p2, x.k3};
  };
  c.D1 = d(rig.lens.left);
  c.D2 = d(rig.lens.right);
  c.R = sim::rotation_from_vector(rig.lens.right_rotation).transpose();
  c.T = -c.R * Eigen::Vector3d(rig.baseline, 0.0, 0.0);
  return with_rectification(c);
}

}  // namespace diffbot::vision
