#include "scenario/scenario_keys.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <sstream>

namespace diffbot::sim {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

/// The value as the user wrote it, for messages; an empty one stays visible.
std::string shown(const std::string& text) {
  const std::string t = trim(text);
  return t.empty() ? "''" : t;
}

[[noreturn]] void bad_value(const std::string& key, const std::string& text, const std::string& problem,
                            const std::string& range) {
  throw ScenarioError(key + " = " + shown(text) + " " + problem + ": " + range);
}

std::string seed_range() {
  return "an integer in [0, " + std::to_string(std::numeric_limits<std::uint64_t>::max()) + "]";
}

double parse_number(const std::string& key, const std::string& text) {
  const std::string t = trim(text);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE || !std::isfinite(v))
    throw ScenarioError("scenario key '" + key + "': '" + text + "' is not a finite number");
  return v;
}

std::vector<double> parse_list(const std::string& key, const std::string& text, std::size_t n) {
  std::string t = trim(text);
  if (!t.empty() && t.front() == '[' && t.back() == ']') t = t.substr(1, t.size() - 2);
  std::vector<double> out;
  std::stringstream ss(t);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(parse_number(key, item));
  if (out.size() != n)
    throw ScenarioError("scenario key '" + key + "': expected " + std::to_string(n) +
                        " comma-separated numbers, got '" + text + "'");
  return out;
}

bool parse_bool(const std::string& key, const std::string& text) {
  const std::string t = trim(text);
  if (t == "true" || t == "1" || t == "yes" || t == "on") return true;
  if (t == "false" || t == "0" || t == "no" || t == "off") return false;
  throw ScenarioError("scenario key '" + key + "': '" + text + "' is not a boolean (true/false)");
}

/// The shortest text that reads back to the same double. to_chars gives it; its exponent ("1e+06") is
/// written without the sign and the leading zeros ("1e6"), which reads back the same and is shorter.
std::string fmt_number(double v) {
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  std::string s(buf.data(), res.ptr);
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  std::string exp = s.substr(e + 1);
  const bool negative = !exp.empty() && exp.front() == '-';
  if (!exp.empty() && (exp.front() == '+' || exp.front() == '-')) exp.erase(0, 1);
  const auto nz = exp.find_first_not_of('0');
  exp = nz == std::string::npos ? "0" : exp.substr(nz);
  return s.substr(0, e + 1) + (negative ? "-" : "") + exp;
}

template <typename V>
std::string fmt_list(const V& v) {
  std::string s = "[";
  for (int i = 0; i < v.size(); ++i) {
    if (i) s += ", ";
    s += fmt_number(v(i));
  }
  return s + "]";
}

struct Key {
  std::function<void(Scenario&, const std::string& key, const std::string& value)> set;
  std::function<std::string(const Scenario&)> get;
};

using Registry = std::vector<std::pair<std::string, Key>>;

void add_number(Registry& r, const std::string& name, std::function<double&(Scenario&)> ref) {
  r.push_back({name, Key{[ref](Scenario& s, const std::string& k, const std::string& v) {
                           ref(s) = parse_number(k, v);
                         },
                         [ref](const Scenario& s) {
                           Scenario copy = s;
                           return fmt_number(ref(copy));
                         }}});
}

template <int N>
void add_vector(Registry& r, const std::string& name,
                std::function<Eigen::Matrix<double, N, 1>&(Scenario&)> ref) {
  r.push_back({name, Key{[ref](Scenario& s, const std::string& k, const std::string& v) {
                           const auto l = parse_list(k, v, N);
                           for (int i = 0; i < N; ++i) ref(s)(i) = l[static_cast<std::size_t>(i)];
                         },
                         [ref](const Scenario& s) {
                           Scenario copy = s;
                           return fmt_list(ref(copy));
                         }}});
}

template <typename E>
void add_enum(Registry& r, const std::string& name, std::function<E&(Scenario&)> ref,
              std::vector<std::pair<std::string, E>> names) {
  r.push_back({name, Key{[ref, names](Scenario& s, const std::string& k, const std::string& v) {
                           const std::string t = trim(v);
                           std::string options;
                           for (const auto& [n, e] : names) {
                             if (n == t) {
                               ref(s) = e;
                               return;
                             }
                             if (!options.empty()) options += '|';
                             options += n;
                           }
                           throw ScenarioError("scenario key '" + k + "': '" + v + "' is not one of " +
                                               options);
                         },
                         [ref, names](const Scenario& s) {
                           Scenario copy = s;
                           for (const auto& [n, e] : names)
                             if (ref(copy) == e) return n;
                           return std::string("?");
                         }}});
}

void add_params(Registry& r, const std::string& prefix,
                std::function<core::RobotParams<double>&(Scenario&)> p) {
  add_number(r, prefix + "R", [p](Scenario& s) -> double& { return p(s).R; });
  add_number(r, prefix + "d", [p](Scenario& s) -> double& { return p(s).d; });
  add_number(r, prefix + "r", [p](Scenario& s) -> double& { return p(s).r; });
  add_number(r, prefix + "mc", [p](Scenario& s) -> double& { return p(s).mc; });
  add_number(r, prefix + "mw", [p](Scenario& s) -> double& { return p(s).mw; });
  add_number(r, prefix + "Ic", [p](Scenario& s) -> double& { return p(s).Ic; });
  add_number(r, prefix + "Iw", [p](Scenario& s) -> double& { return p(s).Iw; });
  add_number(r, prefix + "Im", [p](Scenario& s) -> double& { return p(s).Im; });
  add_number(r, prefix + "Ra", [p](Scenario& s) -> double& { return p(s).Ra; });
  add_number(r, prefix + "La", [p](Scenario& s) -> double& { return p(s).La; });
  add_number(r, prefix + "KE", [p](Scenario& s) -> double& { return p(s).KE; });
  add_number(r, prefix + "N", [p](Scenario& s) -> double& { return p(s).N; });
  add_number(r, prefix + "KT", [p](Scenario& s) -> double& { return p(s).KT; });
  add_number(r, prefix + "d11", [p](Scenario& s) -> double& { return p(s).d11; });
  add_number(r, prefix + "d22", [p](Scenario& s) -> double& { return p(s).d22; });
}

void add_ekf(Registry& r, const std::string& prefix, std::function<core::EkfSettings<double>&(Scenario&)> e) {
  add_number(r, prefix + "p0", [e](Scenario& s) -> double& { return e(s).p0; });
  add_number(r, prefix + "r", [e](Scenario& s) -> double& { return e(s).r; });
  add_number(r, prefix + "q", [e](Scenario& s) -> double& { return e(s).q; });
  add_number(r, prefix + "eta", [e](Scenario& s) -> double& { return e(s).eta; });
}

/// The baselines' own tuning (docs/controllers.md); T, u_max and the nominal parameters are shared.
void add_baseline_keys(Registry& r) {
  add_vector<3>(r, "nbc.k1", [](Scenario& s) -> Eigen::Vector3d& { return s.nbc.k1; });
  add_vector<2>(r, "nbc.k2", [](Scenario& s) -> Eigen::Vector2d& { return s.nbc.k2; });
  add_vector<2>(r, "nbc.k3", [](Scenario& s) -> Eigen::Vector2d& { return s.nbc.k3; });
  add_number(r, "nbc.k_lateral", [](Scenario& s) -> double& { return s.nbc.k_lateral; });
  add_number(r, "nbc.prior_pose", [](Scenario& s) -> double& { return s.nbc.prior_pose; });
  add_number(r, "nbc.prior_wheel", [](Scenario& s) -> double& { return s.nbc.prior_wheel; });
  add_number(r, "nbc.prior_current", [](Scenario& s) -> double& { return s.nbc.prior_current; });
  add_ekf(r, "nbc.ekf_pose.", [](Scenario& s) -> core::EkfSettings<double>& { return s.nbc.ekf_pose; });
  add_ekf(r, "nbc.ekf_wheel.", [](Scenario& s) -> core::EkfSettings<double>& { return s.nbc.ekf_wheel; });
  add_ekf(r, "nbc.ekf_current.", [](Scenario& s) -> core::EkfSettings<double>& { return s.nbc.ekf_current; });

  add_number(r, "hosm.lambda", [](Scenario& s) -> double& { return s.hosm.lambda; });
  add_number(r, "hosm.k_lateral", [](Scenario& s) -> double& { return s.hosm.k_lateral; });
  add_number(r, "hosm.wheel_bound", [](Scenario& s) -> double& { return s.hosm.wheel_bound; });
  add_number(r, "hosm.current_bound", [](Scenario& s) -> double& { return s.hosm.current_bound; });
  add_number(r, "hosm.wheel_v_max", [](Scenario& s) -> double& { return s.hosm.wheel_v_max; });
  add_number(r, "hosm.current_v_max", [](Scenario& s) -> double& { return s.hosm.current_v_max; });

  add_number(r, "pi.k_x", [](Scenario& s) -> double& { return s.pi.k_x; });
  add_number(r, "pi.k_y", [](Scenario& s) -> double& { return s.pi.k_y; });
  add_number(r, "pi.k_theta", [](Scenario& s) -> double& { return s.pi.k_theta; });
  add_number(r, "pi.lambda", [](Scenario& s) -> double& { return s.pi.lambda; });
  add_number(r, "pi.tracking_time", [](Scenario& s) -> double& { return s.pi.tracking_time; });
  r.push_back({"pi.feedforward",
               Key{[](Scenario& s, const std::string& k, const std::string& v) {
                     s.pi.feedforward = parse_bool(k, v);
                   },
                   [](const Scenario& s) { return std::string(s.pi.feedforward ? "true" : "false"); }}});
}

Registry build_registry() {
  Registry r;
  r.push_back({"name", Key{[](Scenario& s, const std::string&, const std::string& v) { s.name = trim(v); },
                           [](const Scenario& s) { return s.name; }}});
  add_number(r, "T", [](Scenario& s) -> double& { return s.T; });
  add_number(r, "duration", [](Scenario& s) -> double& { return s.duration; });
  r.push_back(
      {"seed", Key{[](Scenario& s, const std::string& k, const std::string& v) { s.seed = parse_seed(k, v); },
                   [](const Scenario& s) { return std::to_string(s.seed); }}});
  add_vector<3>(r, "start", [](Scenario& s) -> Eigen::Vector3d& { return s.start; });
  add_vector<3>(r, "goal", [](Scenario& s) -> Eigen::Vector3d& { return s.goal; });

  add_params(r, "plant.", [](Scenario& s) -> core::RobotParams<double>& { return s.plant.robot; });
  add_number(r, "plant.payload", [](Scenario& s) -> double& { return s.plant.payload; });
  add_number(r, "plant.u_max", [](Scenario& s) -> double& { return s.plant.u_max; });
  add_enum<Integrator>(r, "plant.integrator", [](Scenario& s) -> Integrator& { return s.plant.integrator; },
                       {{"rk4", Integrator::kRk4}, {"euler", Integrator::kEuler}});
  r.push_back({"plant.substeps", Key{[](Scenario& s, const std::string& k, const std::string& v) {
                                       const double d = parse_number(k, v);
                                       if (d < 1 || d != std::floor(d) || d > 1e6)
                                         throw ScenarioError("scenario key '" + k + "': '" + v +
                                                             "' is not an integer >= 1");
                                       s.plant.substeps = static_cast<int>(d);
                                     },
                                     [](const Scenario& s) { return std::to_string(s.plant.substeps); }}});

  add_enum<Scalar>(r, "controller.scalar", [](Scenario& s) -> Scalar& { return s.scalar; },
                   {{"double", Scalar::kDouble}, {"float", Scalar::kFloat}});
  add_params(r, "controller.nominal.",
             [](Scenario& s) -> core::RobotParams<double>& { return s.ionc.nominal; });
  add_vector<3>(r, "controller.k1", [](Scenario& s) -> Eigen::Vector3d& { return s.ionc.gains.k1; });
  add_vector<2>(r, "controller.k2", [](Scenario& s) -> Eigen::Vector2d& { return s.ionc.gains.k2; });
  add_number(r, "controller.k_lateral", [](Scenario& s) -> double& { return s.ionc.gains.k_lateral; });
  // P and R of (33) are kept diagonal and equal for both wheels, as the robot is symmetric.
  r.push_back({"controller.P", Key{[](Scenario& s, const std::string& k, const std::string& v) {
                                     s.ionc.law.P = Eigen::Matrix2d::Identity() * parse_number(k, v);
                                   },
                                   [](const Scenario& s) { return fmt_number(s.ionc.law.P(0, 0)); }}});
  r.push_back({"controller.R", Key{[](Scenario& s, const std::string& k, const std::string& v) {
                                     s.ionc.law.R = Eigen::Matrix2d::Identity() * parse_number(k, v);
                                   },
                                   [](const Scenario& s) { return fmt_number(s.ionc.law.R(0, 0)); }}});
  add_number(r, "controller.u_max", [](Scenario& s) -> double& { return s.ionc.u_max; });
  r.push_back({"controller.feedforward",
               Key{[](Scenario& s, const std::string& k, const std::string& v) {
                     s.ionc.feedforward = parse_bool(k, v);
                   },
                   [](const Scenario& s) { return std::string(s.ionc.feedforward ? "true" : "false"); }}});
  r.push_back({"controller.twist_ahead",
               Key{[](Scenario& s, const std::string& k, const std::string& v) {
                     s.ionc.twist_ahead = parse_bool(k, v);
                   },
                   [](const Scenario& s) { return std::string(s.ionc.twist_ahead ? "true" : "false"); }}});
  add_enum<core::LookAhead>(r, "controller.look_ahead",
                            [](Scenario& s) -> core::LookAhead& { return s.ionc.look_ahead; },
                            {{"predict", core::LookAhead::kPredict}, {"hold", core::LookAhead::kHold}});
  add_enum<core::InputGainModel>(
      r, "controller.input_gains", [](Scenario& s) -> core::InputGainModel& { return s.ionc.input_gains; },
      {{"euler", core::InputGainModel::kEuler}, {"zoh", core::InputGainModel::kZeroOrderHold}});
  add_number(r, "controller.beta", [](Scenario& s) -> double& { return s.ionc.rhonn.beta; });
  for (unsigned i = 0; i < core::kNeurons; ++i) {
    const std::string p = "controller.ekf" + std::to_string(i + 1) + ".";
    add_number(r, p + "p0", [i](Scenario& s) -> double& { return s.ionc.rhonn.ekf[i].p0; });
    add_number(r, p + "r", [i](Scenario& s) -> double& { return s.ionc.rhonn.ekf[i].r; });
    add_number(r, p + "q", [i](Scenario& s) -> double& { return s.ionc.rhonn.ekf[i].q; });
    add_number(r, p + "eta", [i](Scenario& s) -> double& { return s.ionc.rhonn.ekf[i].eta; });
  }

  add_enum<ControllerType>(r, "controller.type", [](Scenario& s) -> ControllerType& { return s.controller; },
                           {{"ionc", ControllerType::kIonc},
                            {"nbc", ControllerType::kNbc},
                            {"hosm", ControllerType::kHosm},
                            {"pi", ControllerType::kPi}});
  add_baseline_keys(r);

  add_number(r, "planner.k_d", [](Scenario& s) -> double& { return s.planner.k_d; });
  add_number(r, "planner.k_o", [](Scenario& s) -> double& { return s.planner.k_o; });
  add_number(r, "planner.v_nominal", [](Scenario& s) -> double& { return s.planner.v_nominal; });
  add_number(r, "planner.kappa_v", [](Scenario& s) -> double& { return s.planner.kappa_v; });
  add_number(r, "planner.omega_max", [](Scenario& s) -> double& { return s.planner.omega_max; });
  add_number(r, "planner.goal_tolerance", [](Scenario& s) -> double& { return s.planner.goal_tolerance; });

  add_number(r, "reference.v_max", [](Scenario& s) -> double& { return s.limits.v_max; });
  add_number(r, "reference.omega_max", [](Scenario& s) -> double& { return s.limits.omega_max; });
  add_number(r, "reference.wheel_speed_max", [](Scenario& s) -> double& { return s.limits.wheel_speed_max; });
  add_number(r, "reference.wheel_accel_max", [](Scenario& s) -> double& { return s.limits.wheel_accel_max; });

  add_number(r, "noise.pose", [](Scenario& s) -> double& { return s.noise.pose; });
  add_number(r, "noise.wheel_speed", [](Scenario& s) -> double& { return s.noise.wheel_speed; });
  add_number(r, "noise.current", [](Scenario& s) -> double& { return s.noise.current; });

  add_number(r, "disturbance.pulse_start", [](Scenario& s) -> double& { return s.disturbance.pulse_start; });
  add_number(r, "disturbance.pulse_duration",
             [](Scenario& s) -> double& { return s.disturbance.pulse_duration; });
  add_vector<2>(r, "disturbance.pulse_torque",
                [](Scenario& s) -> Eigen::Vector2d& { return s.disturbance.pulse_torque; });
  add_number(r, "disturbance.noise", [](Scenario& s) -> double& { return s.disturbance.noise; });

  add_enum<ReferenceMode>(r, "references", [](Scenario& s) -> ReferenceMode& { return s.references; },
                          {{"vision", ReferenceMode::kVision}, {"truth", ReferenceMode::kTruth}});
  add_number(r, "vision.rate", [](Scenario& s) -> double& { return s.vision.rate; });
  add_number(r, "vision.noise", [](Scenario& s) -> double& { return s.vision.noise; });
  add_number(r, "vision.gain", [](Scenario& s) -> double& { return s.vision.gain; });
  add_number(r, "vision.focal_px", [](Scenario& s) -> double& { return s.vision.focal_px; });
  add_number(r, "vision.baseline", [](Scenario& s) -> double& { return s.vision.baseline; });
  add_number(r, "vision.lost_start", [](Scenario& s) -> double& { return s.vision.lost_start; });
  add_number(r, "vision.lost_duration", [](Scenario& s) -> double& { return s.vision.lost_duration; });
  add_number(r, "vision.reference_timeout",
             [](Scenario& s) -> double& { return s.vision.reference_timeout; });
  r.push_back(
      {"vision.rearm",
       Key{[](Scenario& s, const std::string& k, const std::string& v) { s.vision.rearm = parse_bool(k, v); },
           [](const Scenario& s) { return std::string(s.vision.rearm ? "true" : "false"); }}});

  add_number(r, "bus.loss", [](Scenario& s) -> double& { return s.bus.loss; });
  add_number(r, "bus.corruption", [](Scenario& s) -> double& { return s.bus.corruption; });
  add_number(r, "bus.duplication", [](Scenario& s) -> double& { return s.bus.duplication; });
  add_number(r, "bus.reorder", [](Scenario& s) -> double& { return s.bus.reorder; });
  add_number(r, "bus.latency_us", [](Scenario& s) -> double& { return s.bus.latency_us; });
  add_number(r, "bus.jitter_us", [](Scenario& s) -> double& { return s.bus.jitter_us; });
  add_number(r, "bus.bus_off_start", [](Scenario& s) -> double& { return s.bus.bus_off_start; });
  add_number(r, "bus.bus_off_duration", [](Scenario& s) -> double& { return s.bus.bus_off_duration; });
  add_number(r, "bus.reference_rate", [](Scenario& s) -> double& { return s.bus.reference_rate; });
  add_number(r, "bus.reference_stop_at", [](Scenario& s) -> double& { return s.bus.reference_stop_at; });
  add_number(r, "bus.reference_resume_at", [](Scenario& s) -> double& { return s.bus.reference_resume_at; });
  add_number(r, "bus.enable_at", [](Scenario& s) -> double& { return s.bus.enable_at; });
  add_number(r, "bus.clear_at", [](Scenario& s) -> double& { return s.bus.clear_at; });
  add_number(r, "bus.estop_at", [](Scenario& s) -> double& { return s.bus.estop_at; });
  add_number(r, "bus.counts_per_rev", [](Scenario& s) -> double& { return s.bus.counts_per_rev; });
  add_number(r, "bus.micro_step_us", [](Scenario& s) -> double& { return s.bus.micro_step_us; });
  add_number(r, "bus.controller_phase_us", [](Scenario& s) -> double& { return s.bus.controller_phase_us; });
  return r;
}

const Registry& registry() {
  static const Registry r = build_registry();
  return r;
}

void flatten(const YAML::Node& node, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>& out, const std::string& path) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string k = kv.first.as<std::string>();
      flatten(kv.second, prefix.empty() ? k : prefix + "." + k, out, path);
    }
  } else if (node.IsSequence()) {
    std::string joined;
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (!node[i].IsScalar()) throw ScenarioError(path + ": key '" + prefix + "' must be a list of numbers");
      if (i) joined += ',';
      joined += node[i].as<std::string>();
    }
    out.emplace_back(prefix, joined);
  } else if (node.IsScalar()) {
    out.emplace_back(prefix, node.as<std::string>());
  } else if (node.IsNull()) {
    throw ScenarioError(path + ": key '" + prefix + "' has no value");
  }
}

}  // namespace

void set_scenario_key(Scenario& s, const std::string& key, const std::string& value) {
  for (const auto& [name, k] : registry()) {
    if (name == key) {
      k.set(s, key, value);
      return;
    }
  }
  throw ScenarioError("unknown scenario key '" + key + "' (diffbot-sim --list-keys shows them all)");
}

void load_scenario_file(Scenario& s, const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw ScenarioError("scenario file '" + path + "' not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ScenarioError("scenario file '" + path + "': " + e.what());
  }
  if (!root.IsMap()) throw ScenarioError("scenario file '" + path + "': top level must be a map of keys");
  std::vector<std::pair<std::string, std::string>> entries;
  flatten(root, "", entries, path);
  for (const auto& [key, value] : entries) {
    try {
      set_scenario_key(s, key, value);
    } catch (const ScenarioError& e) {
      throw ScenarioError(path + ": " + e.what());
    }
  }
}

void apply_override(Scenario& s, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError("--set '" + assignment + "': expected key=value");
  set_scenario_key(s, trim(assignment.substr(0, eq)), assignment.substr(eq + 1));
}

std::vector<std::pair<std::string, std::string>> scenario_keys(const Scenario& s) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [name, k] : registry()) out.emplace_back(name, k.get(s));
  return out;
}

Eigen::Vector3d parse_vector3(const std::string& what, const std::string& text) {
  const auto l = parse_list(what, text, 3);
  return {l[0], l[1], l[2]};
}

std::uint64_t parse_seed(const std::string& what, const std::string& text) {
  const std::string range = seed_range();
  const std::string t = trim(text);
  const bool digits = !t.empty() && t.find_first_not_of("0123456789") == std::string::npos;
  const bool negative =
      t.size() > 1 && t.front() == '-' && t.find_first_not_of("0123456789", 1) == std::string::npos;
  if (negative) bad_value(what, text, "is out of range", range);
  if (!digits) bad_value(what, text, "is not a decimal integer", range);
  std::uint64_t v = 0;
  const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
  if (res.ec == std::errc::result_out_of_range) bad_value(what, text, "is out of range", range);
  if (res.ec != std::errc{} || res.ptr != t.data() + t.size())
    bad_value(what, text, "is not a decimal integer", range);
  return v;
}

}  // namespace diffbot::sim
