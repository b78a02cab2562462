#include "diffbot/config/yaml_file.hpp"

#include <filesystem>
#include <map>

namespace diffbot::config {

namespace {

void check(const YAML::Node& node, const std::string& prefix, const std::string& path) {
  if (node.IsMap()) {
    std::map<std::string, int> seen;  // key -> line (1-based) of its first occurrence
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      const int line = kv.first.Mark().line + 1;
      const std::string name = prefix.empty() ? key : prefix + "." + key;
      if (const auto [it, fresh] = seen.emplace(key, line); !fresh)
        throw YamlFileError(path + ":" + std::to_string(line) + ": key '" + name +
                            "' given twice (first on line " + std::to_string(it->second) +
                            "); each key may appear once");
      check(kv.second, name, path);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      check(node[i], prefix + "[" + std::to_string(i) + "]", path);
  }
}

}  // namespace

void refuse_duplicate_keys(const YAML::Node& node, const std::string& path) { check(node, "", path); }

YAML::Node load_yaml_file(const std::string& path, const std::string& what) {
  if (!std::filesystem::is_regular_file(path)) throw YamlFileError(what + " '" + path + "' not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw YamlFileError(what + " '" + path + "': " + e.what());
  }
  refuse_duplicate_keys(root, path);
  return root;
}

}  // namespace diffbot::config
