#pragma once
/// Where stereo pairs come from, for tools that take a sequence of pairs (diffbot-calibrate): image files
/// now; a live camera pair implements the same interface.

#include <optional>
#include <string>
#include <vector>

#include "diffbot/vision/image.hpp"

namespace diffbot::vision {

struct FramePair {
  Image left, right;
  std::string name;  ///< how to refer to the pair in messages (its file names, or a capture index)
};

class FramePairSource {
 public:
  virtual ~FramePairSource() = default;
  /// The next pair, or nullopt at the end. Throws std::runtime_error naming what cannot be read.
  virtual std::optional<FramePair> next() = 0;

 protected:
  FramePairSource() = default;
  FramePairSource(const FramePairSource&) = default;
  FramePairSource& operator=(const FramePairSource&) = default;
};

/// PNG pairs from two lists of files, taken pairwise in order.
class FilePairSource final : public FramePairSource {
 public:
  /// Throws std::invalid_argument when the lists are empty or differ in length.
  FilePairSource(std::vector<std::string> left, std::vector<std::string> right);
  /// The files matching two glob patterns (e.g. 'dir/left_*.png'), each sorted by name. Throws
  /// std::invalid_argument naming a pattern that matches nothing, or counts that differ.
  static FilePairSource from_globs(const std::string& left_pattern, const std::string& right_pattern);
  /// left_<n>.png / right_<n>.png of a directory in numeric order. Throws std::invalid_argument naming a
  /// missing directory, a frame without its partner, or a directory without pairs.
  static FilePairSource from_dir(const std::string& dir);

  std::optional<FramePair> next() override;
  [[nodiscard]] std::size_t size() const { return left_.size(); }
  [[nodiscard]] const std::vector<std::string>& left_files() const { return left_; }
  [[nodiscard]] const std::vector<std::string>& right_files() const { return right_; }

 private:
  std::vector<std::string> left_, right_;
  std::size_t next_ = 0;
};

}  // namespace diffbot::vision
