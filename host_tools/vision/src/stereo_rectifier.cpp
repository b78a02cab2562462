#include "diffbot/vision/stereo_rectifier.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace diffbot::vision {

struct StereoRectifier::Maps {
  cv::Mat xy[2], interp[2];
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
    : calibration_(calibration), maps_(std::make_unique<Maps>()) {
  if (const std::string err = calibration_.validate(); !err.empty())
    throw std::invalid_argument("rectifier: " + err);
  const cv::Size size(calibration_.width, calibration_.height);
  const StereoCalibration& c = calibration_;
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

void use_rectifier(PipelineConfig& config, std::shared_ptr<const StereoRectifier> rectifier) {
  config.rig = rectifier->calibration().rectified_rig();
  config.rig_frame = rectifier->calibration().rig_frame();
  config.pair_transform = std::move(rectifier);
}

}  // namespace diffbot::vision
