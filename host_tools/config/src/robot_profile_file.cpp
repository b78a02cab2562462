#include "diffbot/config/robot_profile_file.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace diffbot::config {

namespace {

using core::ProfileField;

std::string number_text(double v) {
  char buf[32];
  if (v == std::floor(v) && std::abs(v) < 1e15) {  // whole numbers without an exponent: 2000, not 2e+03
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.17g", v);
  // The shortest form that reads back exactly.
  for (int prec = 1; prec <= 17; ++prec) {
    char b[32];
    std::snprintf(b, sizeof b, "%.*g", prec, v);
    if (std::strtod(b, nullptr) == v) return b;
  }
  return buf;
}

std::string where(const std::string& path, const YAML::Node& n) {
  return path + ":" + std::to_string(n.Mark().line + 1);
}

[[noreturn]] void refuse(const std::string& at, const std::string& message) {
  throw YamlFileError(at + ": " + message);
}

double read_number(const YAML::Node& value, const std::string& key, ProfileField f, const std::string& at) {
  const std::string range = field_range_text(f);
  if (!value.IsScalar()) refuse(at, key + " must be a number: " + range);
  const std::string text = value.Scalar();
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size())
    refuse(at, key + " = '" + text + "' is not a number: " + range);
  if (!core::in_range(f, v)) refuse(at, key + " = " + text + " is out of range: " + range);
  return v;
}

}  // namespace

std::string field_range_text(ProfileField f) {
  const core::ProfileFieldInfo& i = core::field_info(f);
  std::string s = std::string("the ") + i.what;
  if (i.sign) return s + ", -1 or 1";
  s += " in [" + number_text(i.min) + ", " + number_text(i.max) + "]";
  if (i.unit[0] != '\0') s += std::string(" ") + i.unit;
  return s;
}

RobotProfileFile load_robot_profile(const std::string& path) {
  const YAML::Node root = load_yaml_file(path, "robot profile");
  if (!root.IsMap())
    throw YamlFileError("robot profile '" + path + "': top level must be a map (schema, name, robot)");
  RobotProfileFile out;
  out.name = std::filesystem::path(path).stem().string();
  YAML::Node robot;
  bool schema_seen = false;
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    const std::string at = where(path, kv.first);
    if (key == "schema") {
      schema_seen = true;
      if (!kv.second.IsScalar() || kv.second.Scalar() != std::to_string(core::kRobotProfileSchema))
        refuse(at, "schema = '" + (kv.second.IsScalar() ? kv.second.Scalar() : std::string("?")) +
                       "': this firmware reads robot profiles of schema " +
                       std::to_string(core::kRobotProfileSchema));
    } else if (key == "name") {
      if (!kv.second.IsScalar() || kv.second.Scalar().empty()) refuse(at, "name must be a non-empty string");
      out.name = kv.second.Scalar();
    } else if (key == "robot") {
      if (!kv.second.IsMap()) refuse(at, "robot must be a map of the robot's fields");
      robot = kv.second;
    } else {
      refuse(at, "unknown key '" + key + "' (a robot profile has schema, name and robot)");
    }
  }
  if (!schema_seen)
    throw YamlFileError(path + ": schema is missing: 'schema: " + std::to_string(core::kRobotProfileSchema) +
                        "' (the profile layout this firmware reads)");
  if (!robot) throw YamlFileError(path + ": robot is missing: the map of the robot's fields");

  // Every key known and a number in its range; the given values kept apart until the defaults exist.
  core::GivenProfile given{};
  for (const auto& kv : robot) {
    const std::string key = kv.first.Scalar();
    const std::string at = where(path, kv.first);
    const ProfileField f = core::profile_field(key.c_str());
    if (f == ProfileField::kCount)
      refuse(at, "unknown key 'robot." + key + "' (docs/robot_profile.md lists them)");
    given.value[static_cast<std::size_t>(f)] = read_number(kv.second, "robot." + key, f, at);
    given.given |= 1u << static_cast<unsigned>(f);
  }
  if (const ProfileField f = core::missing_required_field(given.given); f != ProfileField::kCount)
    throw YamlFileError(path + ": robot." + core::field_info(f).name + " is missing: " + field_range_text(f) +
                        " (required)");
  // The board completes its build-time profile with the same function (docs/firmware.md).
  out.profile = core::complete_profile<double>(given);
  const ProfileField bad = core::first_invalid_field(out.profile);
  if (bad != ProfileField::kCount)
    throw YamlFileError(path + ": robot." + core::field_info(bad).name +
                        " derived from the given fields is " +
                        number_text(core::profile_value(out.profile, bad)) + ", outside " +
                        field_range_text(bad) + ": give it in the profile");
  if (!(core::inertia_matrix(out.profile.params).determinant() > 0.0))
    throw YamlFileError(path +
                        ": robot mc, mw, Ic, Iw, Im, d, r and R give an inertia matrix M of model (1) "
                        "that is not positive definite");
  return out;
}

std::string robot_profile_yaml(const RobotProfileFile& p) {
  std::ostringstream y;
  y << "schema: " << core::kRobotProfileSchema << "\n";
  y << "name: " << p.name << "\n";
  y << "robot:\n";
  for (std::size_t i = 0; i < core::kProfileFields; ++i) {
    const auto f = static_cast<ProfileField>(i);
    const core::ProfileFieldInfo& info = core::field_info(f);
    y << "  " << info.name << ": " << number_text(core::profile_value(p.profile, f));
    y << "  # " << info.what;
    if (info.unit[0] != '\0') y << " [" << info.unit << "]";
    if (!p.profile.has(f)) y << " (default)";
    y << "\n";
  }
  return y.str();
}

}  // namespace diffbot::config
