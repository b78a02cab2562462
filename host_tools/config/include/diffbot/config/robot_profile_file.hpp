#pragma once
/// Robot profiles as YAML files (docs/robot_profile.md): read with every field range-checked, and written
/// back. Host only; the firmware holds the same profile as core::RobotProfile.
///
///   schema: 1
///   name: paper
///   robot:
///     r: 0.15
///     R: 0.75
///     u_max: 24
///     ...            # every other field optional: geometry_defaults() and derive_limits() fill it in

#include <string>

#include "diffbot/config/yaml_file.hpp"
#include "diffbot/core/robot_profile.hpp"

namespace diffbot::config {

struct RobotProfileFile {
  std::string name;                    ///< `name:`, or the file's stem
  core::RobotProfile<double> profile;  ///< given fields marked in profile.given; the rest defaults
};

/// Reads a profile. Throws YamlFileError with one line naming the file, the line, the key and its range: a
/// missing required field, a value out of range or not a number, an unknown key, a key given twice, a wrong
/// schema version, or a robot model (1) cannot describe (an inertia matrix that is not positive definite).
[[nodiscard]] RobotProfileFile load_robot_profile(const std::string& path);

/// The range of a field as the messages print it: "a wheel radius in [0.01, 1] m".
[[nodiscard]] std::string field_range_text(core::ProfileField f);

/// The profile as YAML (every field, given or not; a comment marks the defaults), read back exactly by
/// load_robot_profile().
[[nodiscard]] std::string robot_profile_yaml(const RobotProfileFile& p);

}  // namespace diffbot::config
