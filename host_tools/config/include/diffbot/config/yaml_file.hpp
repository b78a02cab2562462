#pragma once
/// Reading the project's YAML files (scenarios, campaigns, robot profiles): one loader, so every file is held
/// to the same rules. A key given twice in one map is refused: YAML says keys are unique, and yaml-cpp would
/// keep both and let the reader pick one silently. Host only.

#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>

namespace diffbot::config {

/// A file that cannot be used, in one line that names the file and, where there is one, the key and line.
class YamlFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Loads `path` ("scenario file", "campaign file", ... in `what` for the messages). Throws YamlFileError when
/// the file is missing or not a regular file, does not parse, or holds a key twice in one map (at any depth).
[[nodiscard]] YAML::Node load_yaml_file(const std::string& path, const std::string& what);

/// Throws YamlFileError naming the first key that `node` (or any map below it) holds twice, with both lines.
void refuse_duplicate_keys(const YAML::Node& node, const std::string& path);

}  // namespace diffbot::config
