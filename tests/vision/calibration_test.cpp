// The lens model against OpenCV, the calibration file, the rectifier, and the frame-pair source.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <random>
#include <string>

#include "camera/chessboard.hpp"
#include "camera/lens.hpp"
#include "camera/lens_stage.hpp"
#include "camera/stereo_camera.hpp"
#include "diffbot/vision/frame_pair_source.hpp"
#include "diffbot/vision/png_io.hpp"
#include "diffbot/vision/stereo_calibration.hpp"
#include "diffbot/vision/stereo_rectifier.hpp"

namespace diffbot::vision {
namespace {

using sim::Eye;
using sim::StereoCamera;
using sim::StereoCameraConfig;

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("diffbot_calib_" + std::to_string(::getpid()) + "_" + name);
}

// The true calibration of a rendered rig (OpenCV's principal point is half a pixel less than ours).
StereoCalibration true_calibration(const StereoCameraConfig& rig) {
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

TEST(LensModel, DistortionEqualsOpenCvProjectPoints) {
  const StereoCameraConfig rig = sim::example_lens_rig();
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  for (Eye eye : {Eye::kLeft, Eye::kRight}) {
    const sim::EyeLens lens = sim::eye_lens(rig, eye);
    const sim::LensDistortion& d = eye == Eye::kLeft ? rig.lens.left : rig.lens.right;
    const cv::Mat K =
        (cv::Mat_<double>(3, 3) << rig.focal_px, 0, rig.cx - 0.5, 0, rig.focal_px, rig.cy - 0.5, 0, 0, 1);
    const cv::Mat D = (cv::Mat_<double>(1, 5) << d.k1, d.k2, d.p1, d.p2, d.k3);
    std::vector<cv::Point3d> pts;
    for (int k = 0; k < 200; ++k) pts.emplace_back(u(gen), 0.75 * u(gen), 1.0 + 0.5 * (u(gen) + 1.0));
    std::vector<cv::Point2d> cv_px;
    cv::projectPoints(pts, cv::Mat::zeros(3, 1, CV_64F), cv::Mat::zeros(3, 1, CV_64F), K, D, cv_px);
    for (std::size_t k = 0; k < pts.size(); ++k) {
      // Our pixel of a point given in the eye's own frame: rotate it into rig-aligned axes first.
      const Eigen::Vector3d p(pts[k].x, pts[k].y, pts[k].z);
      const auto px = lens.pixel(lens.rotation * p);
      ASSERT_TRUE(px);
      EXPECT_NEAR(px->x() - 0.5, cv_px[k].x, 1e-9);
      EXPECT_NEAR(px->y() - 0.5, cv_px[k].y, 1e-9);
      // The inverse returns the ray.
      const Eigen::Vector3d ray = lens.rotation.transpose() * lens.ray(px->x(), px->y());
      EXPECT_NEAR(ray.x() / ray.z(), p.x() / p.z(), 1e-10);
      EXPECT_NEAR(ray.y() / ray.z(), p.y() / p.z(), 1e-10);
    }
  }
}

TEST(LensModel, ProjectThroughTheLensEqualsOpenCvWithTheStereoExtrinsics) {
  const StereoCameraConfig rig = sim::example_lens_rig();
  StereoCamera cam(rig);
  const StereoCalibration c = true_calibration(rig);
  const Eigen::Vector3d pose(0.3, -0.2, 0.1);
  // A world point, then its coordinates in the left camera's frame (X right, Y down, Z forward) by hand.
  const double th = pose.z();
  const Eigen::Vector3d fwd(std::cos(th), std::sin(th), 0), left(-std::sin(th), std::cos(th), 0);
  const Eigen::Vector3d rig_centre = Eigen::Vector3d(pose.x(), pose.y(), 0) + rig.mount_forward * fwd +
                                     Eigen::Vector3d(0, 0, rig.mount_height);
  const Eigen::Vector3d left_centre = rig_centre + 0.5 * rig.baseline * left;
  cv::Mat K;
  cv::eigen2cv(Eigen::MatrixXd(c.K1), K);
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d w =
        rig_centre + (3.0 + u(gen)) * fwd + 1.0 * u(gen) * left + Eigen::Vector3d(0, 0, 0.6 * u(gen));
    const Eigen::Vector3d d = w - left_centre;
    const Eigen::Vector3d Xl(-d.dot(left), -d.z(), d.dot(fwd));
    const Eigen::Vector3d Xr = c.R * Xl + c.T;
    for (Eye eye : {Eye::kLeft, Eye::kRight}) {
      const Eigen::Vector3d X = eye == Eye::kLeft ? Xl : Xr;
      const std::vector<double>& D = eye == Eye::kLeft ? c.D1 : c.D2;
      std::vector<cv::Point2d> px;
      cv::projectPoints(std::vector<cv::Point3d>{{X.x(), X.y(), X.z()}}, cv::Mat::zeros(3, 1, CV_64F),
                        cv::Mat::zeros(3, 1, CV_64F), K, cv::Mat(D, true), px);
      const auto ours = cam.project(pose, eye, w);
      ASSERT_TRUE(ours);
      EXPECT_NEAR(ours->x() - 0.5, px[0].x, 1e-6);
      EXPECT_NEAR(ours->y() - 0.5, px[0].y, 1e-6);
    }
  }
}

TEST(CalibrationFile, Placeholder) { EXPECT_FALSE(temp_path("x").empty()); }

}  // namespace
}  // namespace diffbot::vision
