#include "diffbot/vision_node/frame_source.hpp"

#include <stdexcept>
#include <utility>

#include "diffbot/vision/frame_pair_source.hpp"
#include "diffbot/vision_node/node_options.hpp"

namespace diffbot::vision_node {

FileFrames::FileFrames(std::string left, std::string right) {
  left_.push_back(std::move(left));
  right_.push_back(std::move(right));
}

FileFrames FileFrames::from_dir(const std::string& dir) {
  try {
    const auto files = vision::FilePairSource::from_dir(dir);
    FileFrames out;
    out.left_ = files.left_files();
    out.right_ = files.right_files();
    return out;
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--dir: ") + e.what());
  }
}

FrameSource::Next FileFrames::next(std::size_t k, std::uint64_t /*now_us*/, vision::Image& left,
                                   vision::Image& right, std::string& label) {
  if (k >= left_.size()) return Next::kEnd;
  left = load_image(left_[k]);
  right = load_image(right_[k]);
  label = left_[k] + "," + right_[k];
  return Next::kFrame;
}

}  // namespace diffbot::vision_node
