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
#include "diffbot/vision/circle_detector.hpp"
#include "diffbot/vision/frame_pair_source.hpp"
#include "diffbot/vision/png_io.hpp"
#include "diffbot/vision/stereo_calibration.hpp"
#include "diffbot/vision/stereo_rectifier.hpp"
#include "lens_truth.hpp"

namespace diffbot::vision {
namespace {

using sim::Eye;
using sim::StereoCamera;
using sim::StereoCameraConfig;

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("diffbot_calib_" + std::to_string(::getpid()) + "_" + name);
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

TEST(LensModel, ZeroLensKeepsThePinholeRenderersBytes) {
  StereoCameraConfig plain;
  StereoCameraConfig zero = plain;
  zero.lens.oversampling = 3;  // no distortion, no rotation: inactive whatever the oversampling
  EXPECT_FALSE(zero.lens.active());
  StereoCamera a(plain), b(zero);
  Image al, ar, bl, br;
  for (const Eigen::Vector3d& pose : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2.5, -0.6, -0.35)}) {
    a.render(pose, al, ar);
    b.render(pose, bl, br);
    EXPECT_EQ(al.data, bl.data);
    EXPECT_EQ(ar.data, br.data);
  }
  // Any coefficient or a rotation switches the lens on, and then the bytes differ.
  StereoCameraConfig bent = plain;
  bent.lens.right.k1 = -0.05;
  EXPECT_TRUE(bent.lens.active());
  StereoCamera c(bent);
  c.render(Eigen::Vector3d(0, 0, 0), bl, br);
  a.render(Eigen::Vector3d(0, 0, 0), al, ar);
  EXPECT_NE(ar.data, br.data);
  StereoCameraConfig turned = plain;
  turned.lens.right_rotation = Eigen::Vector3d(0.0, 0.0, 1e-3);
  EXPECT_TRUE(turned.lens.active());
}

TEST(StereoRectifier, RectifiedCentroidsOfLensRenderedCirclesAreTheRectifiedCentres) {
  // A fronto-parallel target at 1.2 m through the example lens: circles of 23 px radius, whose centroids the
  // distortion's curvature moves by 0.1-0.2 px. Rectified with the blob's area, each is within 0.03 px of the
  // rectified projection of its centre; without the area (the plain point map) it is not.
  StereoCameraConfig rig = sim::example_lens_rig();
  rig.noise_std = 0.0;
  StereoCamera cam(rig);
  const StereoCalibration c = true_calibration(rig);
  StereoRectifier rect(c);
  const Eigen::Vector3d pose(3.6, -0.8, 0.0);
  const Eigen::Vector3d left_centre(pose.x() + rig.mount_forward, pose.y() + 0.5 * rig.baseline,
                                    rig.mount_height);
  Image l, r;
  cam.render(pose, l, r);
  CircleDetector det;
  std::vector<CircleFeature> found;
  double worst_corrected = 0.0, worst_plain = 0.0;
  for (Eye eye : {Eye::kLeft, Eye::kRight}) {
    const bool right = eye == Eye::kRight;
    det.detect(right ? r : l, DetectorConfig{}, found);
    ASSERT_EQ(found.size(), rig.target.circles.size());
    for (std::size_t i = 0; i < rig.target.circles.size(); ++i) {
      const Eigen::Vector3d d = cam.circle_centre(i) - left_centre;
      const Eigen::Vector3d q =
          (right ? c.P2 : c.P1) * (c.R1 * Eigen::Vector3d(-d.y(), -d.z(), d.x())).homogeneous();
      const Eigen::Vector2d truth(q.x() / q.z() + 0.5, q.y() / q.z() + 0.5);
      double best_c = 1e9, best_p = 1e9;
      for (const CircleFeature& f : found) {
        double x = f.x, y = f.y;
        rect.apply(right, x, y, f.area);
        best_c = std::min(best_c, (Eigen::Vector2d(x, y) - truth).norm());
        x = f.x;
        y = f.y;
        rect.apply(right, x, y, 0.0);
        best_p = std::min(best_p, (Eigen::Vector2d(x, y) - truth).norm());
      }
      worst_corrected = std::max(worst_corrected, best_c);
      worst_plain = std::max(worst_plain, best_p);
    }
  }
  std::printf("worst centroid error: corrected %.4f px, plain %.4f px\n", worst_corrected, worst_plain);
  EXPECT_LT(worst_corrected, 0.03);
  EXPECT_GT(worst_plain, 0.05);
}

StereoCalibration aligned_calibration(double baseline) {
  StereoCalibration c;
  c.width = 640;
  c.height = 480;
  c.K1 << 400.0, 0.0, 319.5, 0.0, 400.0, 239.5, 0.0, 0.0, 1.0;
  c.K2 = c.K1;
  c.D1 = c.D2 = {0.0, 0.0, 0.0, 0.0, 0.0};
  c.T = Eigen::Vector3d(-baseline, 0.0, 0.0);
  return with_rectification(c);
}

TEST(CalibrationFile, RoundTripKeepsEveryEntry) {
  const StereoCalibration c = true_calibration(sim::example_lens_rig());
  const std::string path = temp_path("round.yaml").string();
  write_calibration(path, c);
  const StereoCalibration back = read_calibration(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.width, c.width);
  EXPECT_EQ(back.height, c.height);
  const auto near = [](const auto& a, const auto& b) {
    return (a - b).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + a.cwiseAbs().maxCoeff());
  };
  EXPECT_TRUE(near(back.K1, c.K1));
  EXPECT_TRUE(near(back.K2, c.K2));
  EXPECT_TRUE(near(back.R, c.R));
  EXPECT_TRUE(near(back.T, c.T));
  EXPECT_TRUE(near(back.E, c.E));
  EXPECT_TRUE(near(back.F, c.F));
  EXPECT_TRUE(near(back.R1, c.R1));
  EXPECT_TRUE(near(back.R2, c.R2));
  EXPECT_TRUE(near(back.P1, c.P1));
  EXPECT_TRUE(near(back.P2, c.P2));
  EXPECT_TRUE(near(back.Q, c.Q));
  ASSERT_EQ(back.D1.size(), 5U);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_NEAR(back.D1[i], c.D1[i], 1e-15);
    EXPECT_NEAR(back.D2[i], c.D2[i], 1e-15);
  }
}

TEST(CalibrationFile, MissingFileOrEntryIsNamed) {
  try {
    (void)read_calibration("/nonexistent/stereo.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/stereo.yaml"), std::string::npos);
  }
  const std::string path = temp_path("partial.yaml").string();
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_width" << 640 << "image_height" << 480 << "K1" << cv::Mat::eye(3, 3, CV_64F);
  }
  try {
    (void)read_calibration(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no D1"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(StereoRectifier, AnAlignedRigWithoutDistortionIsTheIdentity) {
  const StereoCalibration c = aligned_calibration(0.3);
  EXPECT_TRUE(c.R1.isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  const StereoRig rig = c.rectified_rig();
  EXPECT_NEAR(rig.focal_px, 400.0, 1e-9);
  EXPECT_NEAR(rig.cx, 320.0, 1e-9);
  EXPECT_NEAR(rig.cy, 240.0, 1e-9);
  EXPECT_NEAR(rig.baseline, 0.3, 1e-12);
  const RigFrame f = c.rig_frame();
  EXPECT_TRUE(f.rotation.isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_LT(f.offset.norm(), 1e-12);
  StereoRectifier rect(c);
  StereoCamera cam(StereoCameraConfig{});
  Image l, r, rl, rr;
  cam.render(Eigen::Vector3d(1.0, -0.5, -0.2), l, r);
  ASSERT_TRUE(rect.apply(l, r, rl, rr));
  EXPECT_EQ(rl.data, l.data);
  EXPECT_EQ(rr.data, r.data);
  for (double x : {0.5, 100.25, 639.5}) {
    for (double area : {0.0, 150.0}) {
      double u = x, v = 0.7 * x;
      rect.apply(true, u, v, area);
      EXPECT_NEAR(u, x, 1e-9);
      EXPECT_NEAR(v, 0.7 * x, 1e-9);
    }
  }
}

TEST(StereoRectifier, RectifiedPointsOfTheExampleRigAreTheRectifiedPinholeProjections) {
  const StereoCameraConfig rig = sim::example_lens_rig();
  const StereoCalibration c = true_calibration(rig);
  StereoRectifier rect(c);
  StereoCamera cam(rig);
  const Eigen::Vector3d pose(0.0, 0.0, 0.0);
  std::mt19937_64 gen(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector3d left_centre(rig.mount_forward, 0.5 * rig.baseline, rig.mount_height);
  for (int k = 0; k < 40; ++k) {
    const Eigen::Vector3d w = left_centre + Eigen::Vector3d(3.0 + u(gen), 1.2 * u(gen), 0.8 * u(gen));
    const Eigen::Vector3d d = w - left_centre;
    const Eigen::Vector3d Xl(-d.y(), -d.z(), d.x());  // left camera frame at pose 0
    double rows[2];
    for (Eye eye : {Eye::kLeft, Eye::kRight}) {
      const bool right = eye == Eye::kRight;
      const auto raw = cam.project(pose, eye, w);
      ASSERT_TRUE(raw);
      double x = raw->x(), y = raw->y();
      rect.apply(right, x, y, 0.0);
      // P1 and P2 both project points of the rectified left frame.
      const Eigen::Vector3d q_rect = (right ? c.P2 : c.P1) * (c.R1 * Xl).homogeneous();
      EXPECT_NEAR(x, q_rect.x() / q_rect.z() + 0.5, 1e-6);
      EXPECT_NEAR(y, q_rect.y() / q_rect.z() + 0.5, 1e-6);
      rows[right ? 1 : 0] = y;
      // The forward map inverts the point map.
      const Eigen::Vector2d back = rect.raw_from_rectified(right, x, y);
      EXPECT_NEAR(back.x(), raw->x(), 1e-8);
      EXPECT_NEAR(back.y(), raw->y(), 1e-8);
    }
    EXPECT_NEAR(rows[0], rows[1], 1e-6);  // rectified: the same row in both images
  }
}

TEST(StereoRectifier, APairOfAnotherSizeIsRefusedAndTheEstimateSaysBadImage) {
  const auto rect = std::make_shared<const StereoRectifier>(aligned_calibration(0.3));
  Image l(320, 240), r(320, 240), ol, orr;
  EXPECT_FALSE(rect->apply(l, r, ol, orr));
  StereoCamera cam(StereoCameraConfig{});
  Image dl, dr;
  cam.render(Eigen::Vector3d(3.8, -0.8, 0.0), dl, dr);
  PipelineConfig config;
  use_rectifier(config, rect, Rectify::kImages);
  StereoPipeline pipe(config, dl, dr);
  EXPECT_EQ(pipe.estimate(l, r).reason, EstimateReason::kBadImage);
}

TEST(StereoRectifier, OnlyTheFiveTermModelIsAccepted) {
  StereoCalibration c = aligned_calibration(0.3);
  c.D1 = {0, 0, 0, 0, 0, 0.1, 0, 0};
  EXPECT_THROW(StereoRectifier{c}, std::invalid_argument);
  c = aligned_calibration(0.3);
  c.P2(0, 3) = -c.P2(0, 3);  // right camera on the left
  EXPECT_THROW(StereoRectifier{c}, std::invalid_argument);
}

TEST(FramePairSource, FilesAreReadInPairsAndBadInputIsNamed) {
  const auto dir = temp_path("pairs");
  std::filesystem::create_directories(dir);
  Image img(8, 6);
  img.fill(10, 20, 30);
  write_png((dir / "left_000.png").string(), img);
  write_png((dir / "right_000.png").string(), img);
  write_png((dir / "left_001.png").string(), img);
  try {
    (void)FilePairSource::from_dir(dir.string());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("left_001.png"), std::string::npos) << e.what();
  }
  write_png((dir / "right_001.png").string(), img);
  FilePairSource s = FilePairSource::from_dir(dir.string());
  EXPECT_EQ(s.size(), 2U);
  int n = 0;
  while (auto p = s.next()) {
    EXPECT_EQ(p->left.data, img.data);
    ++n;
  }
  EXPECT_EQ(n, 2);
  EXPECT_EQ(FilePairSource::from_globs((dir / "left_*.png").string(), (dir / "right_*.png").string()).size(),
            2U);
  EXPECT_THROW(
      (void)FilePairSource::from_globs((dir / "nope_*.png").string(), (dir / "right_*.png").string()),
      std::invalid_argument);
  FilePairSource missing({(dir / "gone.png").string()}, {(dir / "right_000.png").string()});
  EXPECT_THROW((void)missing.next(), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace diffbot::vision
