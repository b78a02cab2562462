#include "diffbot/vision/stereo_calibration.hpp"

#include <Eigen/Core>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace diffbot::vision {
namespace {

template <class M>
cv::Mat to_cv(const M& m) {
  cv::Mat out;
  cv::eigen2cv(Eigen::MatrixXd(m), out);
  return out;
}

template <int R, int C>
Eigen::Matrix<double, R, C> from_cv(const cv::Mat& m, const std::string& key, const std::string& path) {
  if (m.rows != R || m.cols != C) {
    throw std::runtime_error("calibration " + path + ": " + key + " must be " + std::to_string(R) + "x" +
                             std::to_string(C));
  }
  cv::Mat d;
  m.convertTo(d, CV_64F);
  Eigen::Matrix<double, R, C> out;
  cv::cv2eigen(d, out);
  return out;
}

std::vector<cv::Point3f> board_points(const ChessboardSpec& s) {
  std::vector<cv::Point3f> p;
  for (int j = 0; j < s.rows; ++j) {
    for (int i = 0; i < s.cols; ++i) {
      p.emplace_back(static_cast<float>(i * s.square), static_cast<float>(j * s.square), 0.0f);
    }
  }
  return p;
}

std::vector<cv::Point2f> to_cv_points(const std::vector<Eigen::Vector2d>& v) {
  std::vector<cv::Point2f> p;
  p.reserve(v.size());
  for (const Eigen::Vector2d& x : v) p.emplace_back(static_cast<float>(x.x()), static_cast<float>(x.y()));
  return p;
}

}  // namespace

StereoRig StereoCalibration::rectified_rig() const {
  StereoRig rig;
  rig.focal_px = P1(0, 0);
  rig.cx = P1(0, 2) + 0.5;
  rig.cy = P1(1, 2) + 0.5;
  rig.baseline = -P2(0, 3) / P2(0, 0);
  return rig;
}

RigFrame StereoCalibration::rig_frame() const {
  const double b = rectified_rig().baseline;
  const Eigen::Vector3d right_centre = -R.transpose() * T;  // in the left camera's frame
  RigFrame f;
  f.rotation = R1.transpose();
  f.offset = R1.transpose() * Eigen::Vector3d(0.5 * b, 0.0, 0.0) - 0.5 * right_centre;
  return f;
}

std::string StereoCalibration::validate() const {
  if (width <= 0 || height <= 0) return "image size must be > 0";
  const bool finite = K1.allFinite() && K2.allFinite() && R.allFinite() && T.allFinite() && R1.allFinite() &&
                      R2.allFinite() && P1.allFinite() && P2.allFinite();
  if (!finite) return "non-finite matrix entries";
  if (!(P1(0, 0) > 0.0) || !(P2(0, 0) > 0.0) || std::abs(P1(0, 0) - P2(0, 0)) > 1e-9 * P1(0, 0) ||
      std::abs(P1(1, 1) - P1(0, 0)) > 1e-9 * P1(0, 0)) {
    return "P1 and P2 must share one focal length";
  }
  if (std::abs(P1(0, 2) - P2(0, 2)) > 1e-6 || std::abs(P1(1, 2) - P2(1, 2)) > 1e-6) {
    return "P1 and P2 must share the principal point (stereoRectify with CALIB_ZERO_DISPARITY)";
  }
  if (P2(1, 3) != 0.0 || !(P2(0, 3) < 0.0)) return "not a horizontal rig with the right camera on the right";
  return {};
}

StereoCalibration with_rectification(StereoCalibration c, double alpha) {
  cv::Mat R1, R2, P1, P2, Q;
  const cv::Mat K1 = to_cv(c.K1), K2 = to_cv(c.K2), R = to_cv(c.R), T = to_cv(c.T);
  cv::stereoRectify(K1, cv::Mat(c.D1, true), K2, cv::Mat(c.D2, true), cv::Size(c.width, c.height), R, T, R1,
                    R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, alpha);
  c.R1 = from_cv<3, 3>(R1, "R1", "rectification");
  c.R2 = from_cv<3, 3>(R2, "R2", "rectification");
  c.P1 = from_cv<3, 4>(P1, "P1", "rectification");
  c.P2 = from_cv<3, 4>(P2, "P2", "rectification");
  c.Q = from_cv<4, 4>(Q, "Q", "rectification");
  // E = [T]x R, F = K2^-T E K1^-1.
  Eigen::Matrix3d tx;
  tx << 0.0, -c.T.z(), c.T.y(), c.T.z(), 0.0, -c.T.x(), -c.T.y(), c.T.x(), 0.0;
  c.E = tx * c.R;
  c.F = c.K2.inverse().transpose() * c.E * c.K1.inverse();
  return c;
}

void write_calibration(const std::string& path, const StereoCalibration& c) {
  cv::FileStorage fs;
  if (!fs.open(path, cv::FileStorage::WRITE)) throw std::runtime_error("cannot write calibration " + path);
  fs << "image_width" << c.width << "image_height" << c.height;
  fs << "K1" << to_cv(c.K1) << "D1" << cv::Mat(c.D1, true).reshape(1, 1) << "K2" << to_cv(c.K2) << "D2"
     << cv::Mat(c.D2, true).reshape(1, 1);
  fs << "R" << to_cv(c.R) << "T" << to_cv(c.T) << "E" << to_cv(c.E) << "F" << to_cv(c.F);
  fs << "R1" << to_cv(c.R1) << "R2" << to_cv(c.R2) << "P1" << to_cv(c.P1) << "P2" << to_cv(c.P2) << "Q"
     << to_cv(c.Q);
  fs << "rms" << c.rms;
}

StereoCalibration read_calibration(const std::string& path) {
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ)) throw std::runtime_error("cannot read calibration " + path);
  } catch (const cv::Exception&) {
    throw std::runtime_error("calibration " + path + ": not an OpenCV YAML/XML file");
  }
  const auto mat = [&](const char* key) {
    cv::Mat m;
    const cv::FileNode n = fs[key];
    if (n.empty()) throw std::runtime_error("calibration " + path + ": no " + key);
    n >> m;
    if (m.empty()) throw std::runtime_error("calibration " + path + ": " + key + " is not a matrix");
    return m;
  };
  const auto dist = [&](const char* key) {
    cv::Mat m;
    mat(key).convertTo(m, CV_64F);
    m = m.reshape(1, 1);
    return std::vector<double>(m.begin<double>(), m.end<double>());
  };
  StereoCalibration c;
  if (fs["image_width"].empty() || fs["image_height"].empty())
    throw std::runtime_error("calibration " + path + ": no image_width / image_height");
  fs["image_width"] >> c.width;
  fs["image_height"] >> c.height;
  c.K1 = from_cv<3, 3>(mat("K1"), "K1", path);
  c.D1 = dist("D1");
  c.K2 = from_cv<3, 3>(mat("K2"), "K2", path);
  c.D2 = dist("D2");
  c.R = from_cv<3, 3>(mat("R"), "R", path);
  c.T = from_cv<3, 1>(mat("T").reshape(1, 3), "T", path);
  c.E = from_cv<3, 3>(mat("E"), "E", path);
  c.F = from_cv<3, 3>(mat("F"), "F", path);
  c.R1 = from_cv<3, 3>(mat("R1"), "R1", path);
  c.R2 = from_cv<3, 3>(mat("R2"), "R2", path);
  c.P1 = from_cv<3, 4>(mat("P1"), "P1", path);
  c.P2 = from_cv<3, 4>(mat("P2"), "P2", path);
  c.Q = from_cv<4, 4>(mat("Q"), "Q", path);
  if (!fs["rms"].empty()) fs["rms"] >> c.rms;
  if (const std::string err = c.validate(); !err.empty())
    throw std::runtime_error("calibration " + path + ": " + err);
  return c;
}

std::optional<std::vector<Eigen::Vector2d>> find_chessboard(const Image& image, const ChessboardSpec& spec) {
  if (image.empty()) return std::nullopt;
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat grey;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  std::vector<cv::Point2f> corners;
  const cv::Size pattern(spec.cols, spec.rows);
  if (!cv::findChessboardCorners(grey, pattern, corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
    return std::nullopt;
  }
  // A half window of 5 px: the window must stay inside one square pair even for small, distant boards.
  cv::cornerSubPix(grey, corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  std::vector<Eigen::Vector2d> out;
  for (const cv::Point2f& p : corners) out.emplace_back(p.x, p.y);
  return out;
}

CalibrationResult calibrate_stereo(const std::vector<std::vector<Eigen::Vector2d>>& left,
                                   const std::vector<std::vector<Eigen::Vector2d>>& right,
                                   const ChessboardSpec& spec, int width, int height, double alpha,
                                   bool fix_k3) {
  if (left.size() != right.size() || left.size() < 3)
    throw std::invalid_argument("calibration: need at least 3 pairs with corners in both images");
  const auto n = static_cast<std::size_t>(spec.cols * spec.rows);
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> pl, pr;
  for (std::size_t k = 0; k < left.size(); ++k) {
    if (left[k].size() != n || right[k].size() != n)
      throw std::invalid_argument("calibration: pair " + std::to_string(k) + " has the wrong corner count");
    object.push_back(board_points(spec));
    pl.push_back(to_cv_points(left[k]));
    pr.push_back(to_cv_points(right[k]));
  }
  const cv::Size size(width, height);
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-12);
  cv::Mat K1, D1, K2, D2, rv, tv;
  CalibrationResult r;
  const int k3 = fix_k3 ? cv::CALIB_FIX_K3 : 0;
  r.left_rms = cv::calibrateCamera(object, pl, size, K1, D1, rv, tv, k3, criteria);
  r.right_rms = cv::calibrateCamera(object, pr, size, K2, D2, rv, tv, k3, criteria);
  cv::Mat R, T, E, F, per_view;
  const double rms = cv::stereoCalibrate(object, pl, pr, K1, D1, K2, D2, size, R, T, E, F, per_view,
                                         cv::CALIB_USE_INTRINSIC_GUESS | k3, criteria);
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(K1, D1, K2, D2, size, R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, alpha);

  StereoCalibration& c = r.calibration;
  c.width = width;
  c.height = height;
  c.K1 = from_cv<3, 3>(K1, "K1", "result");
  c.K2 = from_cv<3, 3>(K2, "K2", "result");
  c.D1 = std::vector<double>(D1.begin<double>(), D1.end<double>());
  c.D2 = std::vector<double>(D2.begin<double>(), D2.end<double>());
  c.R = from_cv<3, 3>(R, "R", "result");
  c.T = from_cv<3, 1>(T, "T", "result");
  c.E = from_cv<3, 3>(E, "E", "result");
  c.F = from_cv<3, 3>(F, "F", "result");
  c.R1 = from_cv<3, 3>(R1, "R1", "result");
  c.R2 = from_cv<3, 3>(R2, "R2", "result");
  c.P1 = from_cv<3, 4>(P1, "P1", "result");
  c.P2 = from_cv<3, 4>(P2, "P2", "result");
  c.Q = from_cv<4, 4>(Q, "Q", "result");
  c.rms = rms;
  cv::Mat pv;
  per_view.convertTo(pv, CV_64F);
  for (int k = 0; k < pv.rows; ++k) {
    const double a = pv.at<double>(k, 0), b = pv.at<double>(k, 1);
    r.pair_rms.push_back(std::sqrt(0.5 * (a * a + b * b)));
  }
  return r;
}

}  // namespace diffbot::vision
