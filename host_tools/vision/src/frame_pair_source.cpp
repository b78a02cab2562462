#include "diffbot/vision/frame_pair_source.hpp"

#include <glob.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "diffbot/vision/png_io.hpp"

namespace diffbot::vision {
namespace {

std::vector<std::string> glob_files(const std::string& pattern) {
  glob_t g{};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
  std::vector<std::string> out;
  if (rc == 0) {
    for (std::size_t i = 0; i < g.gl_pathc; ++i) out.emplace_back(g.gl_pathv[i]);
  }
  ::globfree(&g);
  if (out.empty()) throw std::invalid_argument("no file matches '" + pattern + "'");
  std::sort(out.begin(), out.end());
  return out;
}

// "left_<digits>.png" -> ("left", n); false for any other name.
bool parse_frame_name(const std::string& file, std::string& side, unsigned long long& n) {
  for (const char* s : {"left_", "right_"}) {
    const std::string prefix(s);
    if (file.rfind(prefix, 0) != 0 || file.size() <= prefix.size() + 4) continue;
    if (file.compare(file.size() - 4, 4, ".png") != 0) continue;
    const std::string digits = file.substr(prefix.size(), file.size() - prefix.size() - 4);
    if (digits.empty() || digits.size() > 18 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      return false;
    }
    side = prefix.substr(0, prefix.size() - 1);
    n = std::stoull(digits);
    return true;
  }
  return false;
}

}  // namespace

FilePairSource::FilePairSource(std::vector<std::string> left, std::vector<std::string> right)
    : left_(std::move(left)), right_(std::move(right)) {
  if (left_.empty()) throw std::invalid_argument("no image pairs given");
  if (left_.size() != right_.size()) {
    throw std::invalid_argument(std::to_string(left_.size()) + " left images but " +
                                std::to_string(right_.size()) + " right images");
  }
}

FilePairSource FilePairSource::from_globs(const std::string& left_pattern, const std::string& right_pattern) {
  return FilePairSource(glob_files(left_pattern), glob_files(right_pattern));
}

FilePairSource FilePairSource::from_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw std::invalid_argument("not a directory: " + dir);
  std::map<unsigned long long, std::pair<std::string, std::string>> pairs;
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::string side;
    unsigned long long n = 0;
    if (!parse_frame_name(entry.path().filename().string(), side, n)) continue;
    (side == "left" ? pairs[n].first : pairs[n].second) = entry.path().string();
  }
  std::vector<std::string> left, right;
  for (const auto& [n, p] : pairs) {
    if (p.first.empty() || p.second.empty()) {
      throw std::invalid_argument("frame " + std::to_string(n) + " lacks its " +
                                  (p.first.empty() ? "left" : "right") + " image (" +
                                  (p.first.empty() ? p.second : p.first) + ")");
    }
    left.push_back(p.first);
    right.push_back(p.second);
  }
  if (left.empty()) throw std::invalid_argument("no left_<n>.png / right_<n>.png pairs in " + dir);
  return FilePairSource(std::move(left), std::move(right));
}

std::optional<FramePair> FilePairSource::next() {
  if (next_ >= left_.size()) return std::nullopt;
  const std::size_t k = next_++;
  FramePair p;
  p.left = read_png(left_[k]);
  p.right = read_png(right_[k]);
  p.name = left_[k] + " + " + right_[k];
  return p;
}

}  // namespace diffbot::vision
