#include "diffbot/vision/stereo_rectifier.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace diffbot::vision {

struct StereoRectifier::Tables {
  cv::Mat xy[2], interp[2];  // CV_16SC2 integer parts, CV_16UC1 interpolation table indices
};

namespace {

cv::Mat mat(const Eigen::MatrixXd& m) {
  cv::Mat out;
  cv::eigen2cv(m, out);
  return out;
}

void remap(const Image& in, Image& out, const cv::Mat& xy, const cv::Mat& interp) {
  out.resize(in.width, in.height);
  const cv::Mat src(in.height, in.width, CV_8UC3, const_cast<std::uint8_t*>(in.data.data()));
  cv::Mat dst(out.height, out.width, CV_8UC3, out.data.data());
  cv::remap(src, dst, xy, interp, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
}

}  // namespace

StereoRectifier::StereoRectifier(const StereoCalibration& calibration)
    : calibration_(calibration), maps_(std::make_unique<Tables>()) {
  if (const std::string err = calibration_.validate(); !err.empty())
    throw std::invalid_argument("rectifier: " + err);
  const cv::Size size(calibration_.width, calibration_.height);
  const StereoCalibration& c = calibration_;
  for (int e = 0; e < 2; ++e) {
    const Eigen::Matrix3d& K = e == 0 ? c.K1 : c.K2;
    const std::vector<double>& D = e == 0 ? c.D1 : c.D2;
    if (D.size() > 5 && std::any_of(D.begin() + 5, D.end(), [](double d) { return d != 0.0; })) {
      throw std::invalid_argument("rectifier: only the distortion terms k1 k2 p1 p2 k3 are supported");
    }
    PointMap& m = points_[e];
    m.fx = K(0, 0);
    m.fy = K(1, 1);
    m.cx = K(0, 2);
    m.cy = K(1, 2);
    const auto d = [&](std::size_t i) { return i < D.size() ? D[i] : 0.0; };
    m.k1 = d(0);
    m.k2 = d(1);
    m.p1 = d(2);
    m.p2 = d(3);
    m.k3 = d(4);
    const Eigen::Matrix3d H = (e == 0 ? c.P1 : c.P2).leftCols<3>() * (e == 0 ? c.R1 : c.R2);
    const Eigen::Matrix3d Hi = H.inverse();
    for (int i = 0; i < 9; ++i) {
      m.H[i] = H(i / 3, i % 3);
      m.Hinv[i] = Hi(i / 3, i % 3);
    }
  }
  cv::initUndistortRectifyMap(mat(c.K1), cv::Mat(c.D1, true), mat(c.R1), mat(c.P1), size, CV_16SC2,
                              maps_->xy[0], maps_->interp[0]);
  cv::initUndistortRectifyMap(mat(c.K2), cv::Mat(c.D2, true), mat(c.R2), mat(c.P2), size, CV_16SC2,
                              maps_->xy[1], maps_->interp[1]);
}

StereoRectifier::~StereoRectifier() = default;

bool StereoRectifier::apply(const Image& left, const Image& right, Image& out_left, Image& out_right) const {
  const auto fits = [&](const Image& i) {
    return i.width == calibration_.width && i.height == calibration_.height &&
           i.data.size() == i.pixel_count() * 3U;
  };
  if (!fits(left) || !fits(right)) return false;
  remap(left, out_left, maps_->xy[0], maps_->interp[0]);
  remap(right, out_right, maps_->xy[1], maps_->interp[1]);
  return true;
}

Eigen::Vector2d StereoRectifier::raw_from_rectified(bool right, double x, double y) const {
  const PointMap& m = points_[right ? 1 : 0];
  const double* H = m.Hinv;
  const double qx = x - 0.5, qy = y - 0.5;
  const double w = H[6] * qx + H[7] * qy + H[8];
  const double px = (H[0] * qx + H[1] * qy + H[2]) / w, py = (H[3] * qx + H[4] * qy + H[5]) / w;
  const double r2 = px * px + py * py;
  const double radial = 1.0 + r2 * (m.k1 + r2 * (m.k2 + r2 * m.k3));
  const double xd = px * radial + 2.0 * m.p1 * px * py + m.p2 * (r2 + 2.0 * px * px);
  const double yd = py * radial + m.p1 * (r2 + 2.0 * py * py) + 2.0 * m.p2 * px * py;
  return {m.cx + m.fx * xd + 0.5, m.cy + m.fy * yd + 0.5};
}

void StereoRectifier::apply(bool right, double& x, double& y, double area) const {
  const PointMap& m = points_[right ? 1 : 0];
  double qx = x, qy = y;
  rectify_point(m, qx, qy);
  if (area > 0.0) {
    // The raw centroid is the mean of h over the blob weighted by h's area scale |J|: to second order
    // c_raw = h(c) + sigma^2 (Laplacian(h) / 2 + J grad(ln |J|)) for a disc-like blob (second moment sigma^2
    // per axis); both terms by central differences over 2 px.
    constexpr double h = 2.0;
    const auto H = [&](double u, double v) { return raw_from_rectified(right, u, v); };
    const auto jac = [&](double u, double v) {
      Eigen::Matrix2d J;
      J.col(0) = (H(u + 1.0, v) - H(u - 1.0, v)) * 0.5;
      J.col(1) = (H(u, v + 1.0) - H(u, v - 1.0)) * 0.5;
      return J;
    };
    const Eigen::Vector2d c = H(qx, qy);
    const Eigen::Vector2d lap =
        (H(qx + h, qy) + H(qx - h, qy) + H(qx, qy + h) + H(qx, qy - h) - 4.0 * c) / (h * h);
    const Eigen::Vector2d grad_log_det(
        (std::log(jac(qx + h, qy).determinant()) - std::log(jac(qx - h, qy).determinant())) / (2.0 * h),
        (std::log(jac(qx, qy + h).determinant()) - std::log(jac(qx, qy - h).determinant())) / (2.0 * h));
    const double second_moment = area / (4.0 * 3.141592653589793);
    const Eigen::Vector2d shift = second_moment * (0.5 * lap + jac(qx, qy) * grad_log_det);
    qx = x - shift.x();
    qy = y - shift.y();
    rectify_point(m, qx, qy);
  }
  x = qx;
  y = qy;
}

void StereoRectifier::rectify_point(const PointMap& m, double& x, double& y) const {
  // OpenCV's pixel convention inside: centres at integers.
  const double xd = (x - 0.5 - m.cx) / m.fx, yd = (y - 0.5 - m.cy) / m.fy;
  double px = xd, py = yd;
  for (int it = 0; it < 20; ++it) {
    const double r2 = px * px + py * py;
    const double radial = 1.0 + r2 * (m.k1 + r2 * (m.k2 + r2 * m.k3));
    const double dradial = m.k1 + r2 * (2.0 * m.k2 + 3.0 * r2 * m.k3);
    const double fx = px * radial + 2.0 * m.p1 * px * py + m.p2 * (r2 + 2.0 * px * px) - xd;
    const double fy = py * radial + m.p1 * (r2 + 2.0 * py * py) + 2.0 * m.p2 * px * py - yd;
    const double j00 = radial + 2.0 * px * px * dradial + 2.0 * m.p1 * py + 6.0 * m.p2 * px;
    const double j01 = 2.0 * px * py * dradial + 2.0 * m.p1 * px + 2.0 * m.p2 * py;
    const double j11 = radial + 2.0 * py * py * dradial + 6.0 * m.p1 * py + 2.0 * m.p2 * px;
    const double det = j00 * j11 - j01 * j01;
    const double sx = (j11 * fx - j01 * fy) / det, sy = (j00 * fy - j01 * fx) / det;
    px -= sx;
    py -= sy;
    if (sx * sx + sy * sy < 1e-28) break;
  }
  const double* H = m.H;
  const double w = H[6] * px + H[7] * py + H[8];
  x = (H[0] * px + H[1] * py + H[2]) / w + 0.5;
  y = (H[3] * px + H[4] * py + H[5]) / w + 0.5;
}

void use_rectifier(PipelineConfig& config, std::shared_ptr<const StereoRectifier> rectifier, Rectify what) {
  config.rig = rectifier->calibration().rectified_rig();
  config.rig_frame = rectifier->calibration().rig_frame();
  if (what == Rectify::kImages) {
    config.pair_transform = std::move(rectifier);
    config.point_transform.reset();
  } else {
    config.point_transform = std::move(rectifier);
    config.pair_transform.reset();
  }
}

}  // namespace diffbot::vision
