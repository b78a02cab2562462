#include "scenario/scenario_keys.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "diffbot/config/yaml_file.hpp"
#include "scenario/controller_dispatch.hpp"
#include "scenario/odometry_settings.hpp"
#include "scenario/target_placement.hpp"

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

/// The values one number accepts, stated with its unit.
struct Range {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;
  bool hi_open = false;
  bool whole = false;    ///< only integers
  std::string what;      ///< "a probability"
  std::string unit;      ///< "s"; empty for pure numbers
  std::string interval;  ///< replaces the printed bounds where they read better in words
  std::string note;      ///< what a special value means ("0: never")

  [[nodiscard]] bool contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (whole && v != std::floor(v)) return false;
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }

  [[nodiscard]] std::string text() const {
    std::string bounds = interval;
    if (bounds.empty())
      bounds =
          std::string(lo_open ? "(" : "[") + fmt_number(lo) + ", " + fmt_number(hi) + (hi_open ? ")" : "]");
    return what + " in " + bounds + (unit.empty() ? "" : " " + unit) +
           (note.empty() ? "" : " (" + note + ")");
  }
};

Range closed(double lo, double hi, std::string what, std::string unit = "") {
  return {lo, hi, false, false, false, std::move(what), std::move(unit), {}, {}};
}
/// (lo, hi]: a quantity that must be positive.
Range positive(double hi, std::string what, std::string unit = "") {
  return {0.0, hi, true, false, false, std::move(what), std::move(unit), {}, {}};
}
Range non_negative(double hi, std::string what, std::string unit = "") {
  return closed(0.0, hi, std::move(what), std::move(unit));
}
Range whole(double lo, double hi, std::string what, std::string unit = "") {
  return {lo, hi, false, false, true, std::move(what), std::move(unit), {}, {}};
}
Range with_note(Range r, std::string note) {
  r.note = std::move(note);
  return r;
}

/// The longest run (a little over 11 days); every time instant of a run lies inside it.
constexpr double kMaxTime = 1e6;
/// At most this many control ticks: kMaxTime at the paper's T = 0.01 s.
constexpr double kMaxTicks = 1e8;
constexpr double kMaxSubsteps = 1e4;  // integration steps per control period

Range probability() { return closed(0.0, 1.0, "a probability"); }
Range time_of_run(std::string what = "a time") { return non_negative(kMaxTime, std::move(what), "s"); }
/// K1, K2 (and NBC's K3) are per-tick contraction factors: the block transform needs |k| < 1.
Range contraction() { return {-1.0, 1.0, true, true, false, "a contraction factor per tick", "", {}, {}}; }
Range ekf_p0() { return positive(1e15, "an initial weight covariance"); }
Range ekf_r() { return positive(1e15, "a measurement noise covariance"); }
Range ekf_q() { return non_negative(1e15, "a process noise covariance"); }
Range ekf_eta() { return positive(100.0, "a learning rate"); }

/// "plant.KT = abc is not a number: a torque constant in (0, 1000] N m/A".
[[noreturn]] void bad_value(const std::string& key, const std::string& text, const std::string& problem,
                            const std::string& range) {
  throw ScenarioError(key + " = " + shown(text) + " " + problem + ": " + range);
}

/// One finite double from `item`; the message names the key, the whole value `text` and what the key accepts.
double parse_double(const std::string& key, const std::string& item, const std::string& text,
                    const std::string& range) {
  const std::string t = trim(item);
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size()) bad_value(key, text, "is not a number", range);
  // Overflow gives an infinity; an underflow is read as the nearest double (a subnormal or zero), so every
  // printed value reads back.
  if (!std::isfinite(v)) bad_value(key, text, "is not a finite number", range);
  return v;
}

double parse_number(const std::string& key, const std::string& text, const Range& range) {
  const double v = parse_double(key, text, text, range.text());
  if (range.whole && v != std::floor(v)) bad_value(key, text, "is not a whole number", range.text());
  if (!range.contains(v)) bad_value(key, text, "is out of range", range.text());
  return v;
}

std::vector<double> parse_list(const std::string& key, const std::string& text, std::size_t n,
                               const std::string& range) {
  std::string t = trim(text);
  if (!t.empty() && t.front() == '[' && t.back() == ']') t = t.substr(1, t.size() - 2);
  std::vector<double> out;
  std::stringstream ss(t);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (trim(item).empty()) bad_value(key, text, "has an empty component", range);
    out.push_back(parse_double(key, item, text, range));
  }
  if (!t.empty() && t.back() == ',') bad_value(key, text, "has an empty component", range);
  if (out.size() != n)
    bad_value(key, text, "is not " + std::to_string(n) + " comma-separated numbers", range);
  return out;
}

std::string seed_range() {
  return "an integer in [0, " + std::to_string(std::numeric_limits<std::uint64_t>::max()) + "]";
}

constexpr const char* kBoolRange = "true or false (also yes/no, on/off, 1/0)";

bool parse_bool(const std::string& key, const std::string& text) {
  const std::string t = trim(text);
  if (t == "true" || t == "1" || t == "yes" || t == "on") return true;
  if (t == "false" || t == "0" || t == "no" || t == "off") return false;
  bad_value(key, text, "is not a boolean", kBoolRange);
}

struct Key {
  std::function<void(Scenario&, const std::string& key, const std::string& value)> set;
  std::function<std::string(const Scenario&)> get;
  std::string range;  ///< what set() accepts, as its messages state it
};

using Registry = std::vector<std::pair<std::string, Key>>;

/// Each key's accessor is written once, for set() and get(); get() only reads through it, so it can take the
/// scenario by const reference without a copy per key.
Scenario& for_reading(const Scenario& s) { return const_cast<Scenario&>(s); }

// Every key is registered with its range: one table, so a key cannot exist without one.

void add_number(Registry& r, const std::string& name, const Range& range,
                std::function<double&(Scenario&)> ref) {
  r.push_back(
      {name, Key{[ref, range](Scenario& s, const std::string& k, const std::string& v) {
                   ref(s) = parse_number(k, v, range);
                 },
                 [ref](const Scenario& s) { return fmt_number(ref(for_reading(s))); }, range.text()}});
}

/// A vector whose components share one range.
template <int N>
void add_vector(Registry& r, const std::string& name, const Range& range,
                std::function<Eigen::Matrix<double, N, 1>&(Scenario&)> ref) {
  const std::string text = "each component " + range.text();
  r.push_back({name, Key{[ref, range, text](Scenario& s, const std::string& k, const std::string& v) {
                           const auto l = parse_list(k, v, N, text);
                           for (double x : l)
                             if (!range.contains(x)) bad_value(k, v, "is out of range", text);
                           for (int i = 0; i < N; ++i) ref(s)(i) = l[static_cast<std::size_t>(i)];
                         },
                         [ref](const Scenario& s) { return fmt_list(ref(for_reading(s))); }, text}});
}

/// A pose [x, y, theta]: positions within a generous workspace, the heading within one turn either way.
void add_pose(Registry& r, const std::string& name, std::function<Eigen::Vector3d&(Scenario&)> ref) {
  const std::array<Range, 3> ranges = {closed(-1e6, 1e6, "x", "m"), closed(-1e6, 1e6, "y", "m"),
                                       Range{-2.0 * std::numbers::pi,
                                             2.0 * std::numbers::pi,
                                             false,
                                             false,
                                             false,
                                             "theta",
                                             "rad",
                                             "[-2 pi, 2 pi]",
                                             {}}};
  const std::string text =
      "a pose [x, y, theta] with " + ranges[0].text() + ", " + ranges[1].text() + ", " + ranges[2].text();
  r.push_back({name, Key{[ref, ranges, text](Scenario& s, const std::string& k, const std::string& v) {
                           const auto l = parse_list(k, v, 3, text);
                           for (std::size_t i = 0; i < 3; ++i)
                             if (!ranges[i].contains(l[i])) bad_value(k, v, "is out of range", text);
                           ref(s) = Eigen::Vector3d(l[0], l[1], l[2]);
                         },
                         [ref](const Scenario& s) { return fmt_list(ref(for_reading(s))); }, text}});
}

template <typename E>
void add_enum(Registry& r, const std::string& name, std::function<E&(Scenario&)> ref,
              std::vector<std::pair<std::string, E>> names) {
  std::string options;
  for (const auto& [n, e] : names) options += (options.empty() ? "" : "|") + n;
  const std::string text = "one of " + options;
  r.push_back({name, Key{[ref, names, text](Scenario& s, const std::string& k, const std::string& v) {
                           const std::string t = trim(v);
                           for (const auto& [n, e] : names) {
                             if (n == t) {
                               ref(s) = e;
                               return;
                             }
                           }
                           throw ScenarioError(k + " = " + shown(v) + " is not " + text);
                         },
                         [ref, names](const Scenario& s) {
                           for (const auto& [n, e] : names)
                             if (ref(for_reading(s)) == e) return n;
                           return std::string("?");
                         },
                         text}});
}

/// A component of the target board's placement: setting it overrides the placement in front of the goal;
/// reading it gives the placement in effect (target_placement()).
void add_target_component(Registry& r, const std::string& name, const Range& range, int component,
                          double TargetSettings::*value, bool TargetSettings::*set) {
  r.push_back(
      {name, Key{[range, value, set](Scenario& s, const std::string& k, const std::string& v) {
                   s.vision.target.*value = parse_number(k, v, range);
                   s.vision.target.*set = true;
                 },
                 [component](const Scenario& s) { return fmt_number(target_placement(s)(component)); },
                 range.text()}});
}

void add_bool(Registry& r, const std::string& name, std::function<bool&(Scenario&)> ref) {
  r.push_back(
      {name,
       Key{[ref](Scenario& s, const std::string& k, const std::string& v) { ref(s) = parse_bool(k, v); },
           [ref](const Scenario& s) { return std::string(ref(for_reading(s)) ? "true" : "false"); },
           kBoolRange}});
}

/// The robot's parameters, for the true plant and for the controllers' nominal model alike. The lower bounds
/// are what the plant model and every controller's configure() need: mc, Ic > 0 keep the inertia matrix
/// positive definite whatever the rest, Ra > 0 for PI's wheel model, La > 0 for the current dynamics, and
/// R, r of at least a millimetre keep that matrix from cancelling to a zero determinant in float32. The upper
/// bounds are generous for a wheeled robot and keep the float32 firmware build finite.
/// A motor direction: +1 or -1 (also "+1").
void add_sign(Registry& r, const std::string& name, std::function<double&(Scenario&)> ref) {
  const std::string range = "+1 or -1";
  r.push_back({name, Key{[ref, range](Scenario& s, const std::string& k, const std::string& v) {
                           const double d = parse_double(k, v, v, range);
                           if (d != 1.0 && d != -1.0) bad_value(k, v, "is not a direction", range);
                           ref(s) = d;
                         },
                         [ref](const Scenario& s) { return fmt_number(ref(for_reading(s))); }, range}});
}

/// drive.protocol and the VESC drives' keys (drive.vesc.*): one key per setting the firmware's link and
/// the emulated VESCs must agree on.
void add_vesc_keys(Registry& r) {
  add_enum<app::DriveProtocol>(
      r, "drive.protocol", [](Scenario& s) -> app::DriveProtocol& { return s.drive.protocol; },
      {{"native", app::DriveProtocol::kNative}, {"vesc", app::DriveProtocol::kVesc}});
  // 255 addresses every VESC: it cannot be one wheel's.
  add_number(r, "drive.vesc.right_id", whole(0.0, 254.0, "a VESC controller id"),
             [](Scenario& s) -> double& { return s.drive.vesc.right_id; });
  add_number(r, "drive.vesc.left_id", whole(0.0, 254.0, "a VESC controller id"),
             [](Scenario& s) -> double& { return s.drive.vesc.left_id; });
  add_sign(r, "drive.vesc.right_sign", [](Scenario& s) -> double& { return s.drive.vesc.right_sign; });
  add_sign(r, "drive.vesc.left_sign", [](Scenario& s) -> double& { return s.drive.vesc.left_sign; });
  add_number(r, "drive.vesc.pole_pairs", positive(1e3, "a pole-pair count", "ERPM per rpm"),
             [](Scenario& s) -> double& { return s.drive.vesc.pole_pairs; });
  add_number(r, "drive.vesc.gear_ratio", positive(1e5, "a gear ratio", "motor turns per wheel turn"),
             [](Scenario& s) -> double& { return s.drive.vesc.gear_ratio; });
  add_number(r, "drive.vesc.tacho_per_motor_rev",
             positive(1e6, "a tachometer resolution", "steps per motor turn"),
             [](Scenario& s) -> double& { return s.drive.vesc.tacho_per_motor_rev; });
  add_enum<app::VinSource>(r, "drive.vesc.vin_source",
                           [](Scenario& s) -> app::VinSource& { return s.drive.vesc.vin_source; },
                           {{"status5", app::VinSource::kStatus5}, {"fixed", app::VinSource::kFixed}});
  // STATUS_5 carries V_in as an int16 of 0.1 V.
  add_number(r, "drive.vesc.vin", positive(3000.0, "a supply voltage", "V"),
             [](Scenario& s) -> double& { return s.drive.vesc.vin; });
  add_number(r, "drive.vesc.vin_noise", non_negative(100.0, "a standard deviation", "V"),
             [](Scenario& s) -> double& { return s.drive.vesc.vin_noise; });
  add_number(r, "drive.vesc.vin_step_at", with_note(time_of_run(), "0: never"),
             [](Scenario& s) -> double& { return s.drive.vesc.vin_step_at; });
  add_number(r, "drive.vesc.vin_step_to", positive(3000.0, "a supply voltage", "V"),
             [](Scenario& s) -> double& { return s.drive.vesc.vin_step_to; });
  add_number(r, "drive.vesc.vin_min", positive(3000.0, "a supply voltage", "V"),
             [](Scenario& s) -> double& { return s.drive.vesc.vin_min; });
  add_number(r, "drive.vesc.vin_max", positive(3000.0, "a supply voltage", "V"),
             [](Scenario& s) -> double& { return s.drive.vesc.vin_max; });
  // VESC Tool offers status rates up to 1 kHz; below 50 Hz a status is older than the 100 Hz tick's period.
  add_number(r, "drive.vesc.status_rate_hz", closed(50.0, 1000.0, "a status rate", "Hz"),
             [](Scenario& s) -> double& { return s.drive.vesc.status_rate_hz; });
  add_number(r, "drive.vesc.duty_max", positive(1.0, "a duty limit"),
             [](Scenario& s) -> double& { return s.drive.vesc.duty_max; });
  add_number(r, "drive.vesc.duty_ramp", with_note(non_negative(1e6, "a duty ramp", "1/s"), "0: no ramp"),
             [](Scenario& s) -> double& { return s.drive.vesc.duty_ramp; });
  add_number(r, "drive.vesc.timeout_ms", positive(1e6, "a command timeout", "ms"),
             [](Scenario& s) -> double& { return s.drive.vesc.timeout_ms; });
  add_number(r, "drive.vesc.left_silent_at", with_note(time_of_run(), "0: never"),
             [](Scenario& s) -> double& { return s.drive.vesc.left_silent_at; });
}

void add_params(Registry& r, const std::string& prefix,
                std::function<core::RobotParams<double>&(Scenario&)> p) {
  add_number(r, prefix + "R", closed(1e-3, 10.0, "a half width", "m"),
             [p](Scenario& s) -> double& { return p(s).R; });
  add_number(r, prefix + "d", non_negative(10.0, "a centre-of-mass to axle distance", "m"),
             [p](Scenario& s) -> double& { return p(s).d; });
  add_number(r, prefix + "r", closed(1e-3, 10.0, "a wheel radius", "m"),
             [p](Scenario& s) -> double& { return p(s).r; });
  add_number(r, prefix + "mc", positive(1e5, "a body mass", "kg"),
             [p](Scenario& s) -> double& { return p(s).mc; });
  add_number(r, prefix + "mw", non_negative(1e5, "a wheel mass", "kg"),
             [p](Scenario& s) -> double& { return p(s).mw; });
  add_number(r, prefix + "Ic", positive(1e6, "a body inertia", "kg m^2"),
             [p](Scenario& s) -> double& { return p(s).Ic; });
  add_number(r, prefix + "Iw", non_negative(1e6, "a wheel inertia", "kg m^2"),
             [p](Scenario& s) -> double& { return p(s).Iw; });
  add_number(r, prefix + "Im", non_negative(1e6, "a wheel inertia", "kg m^2"),
             [p](Scenario& s) -> double& { return p(s).Im; });
  add_number(r, prefix + "Ra", positive(1e4, "an armature resistance", "Ohm"),
             [p](Scenario& s) -> double& { return p(s).Ra; });
  add_number(r, prefix + "La", positive(100.0, "an armature inductance", "H"),
             [p](Scenario& s) -> double& { return p(s).La; });
  add_number(r, prefix + "KE", positive(1e3, "a back-EMF constant", "V s/rad"),
             [p](Scenario& s) -> double& { return p(s).KE; });
  add_number(r, prefix + "N", positive(1e5, "a gear ratio"), [p](Scenario& s) -> double& { return p(s).N; });
  add_number(r, prefix + "KT", positive(1e3, "a torque constant", "N m/A"),
             [p](Scenario& s) -> double& { return p(s).KT; });
  add_number(r, prefix + "d11", non_negative(1e6, "a wheel damping", "N m s/rad"),
             [p](Scenario& s) -> double& { return p(s).d11; });
  add_number(r, prefix + "d22", non_negative(1e6, "a wheel damping", "N m s/rad"),
             [p](Scenario& s) -> double& { return p(s).d22; });
}

/// One EKF's tuning, the ranges its configure() accepts (P0, R, eta > 0, Q >= 0).
void add_ekf(Registry& r, const std::string& prefix, std::function<core::EkfSettings<double>&(Scenario&)> e) {
  add_number(r, prefix + "p0", ekf_p0(), [e](Scenario& s) -> double& { return e(s).p0; });
  add_number(r, prefix + "r", ekf_r(), [e](Scenario& s) -> double& { return e(s).r; });
  add_number(r, prefix + "q", ekf_q(), [e](Scenario& s) -> double& { return e(s).q; });
  add_number(r, prefix + "eta", ekf_eta(), [e](Scenario& s) -> double& { return e(s).eta; });
}

/// The baselines' own tuning (docs/controller_comparison.md); T, u_max and the nominal parameters are shared.
/// The ranges are those of each controller's configure(); negative steering or PI gains would push the robot
/// away from the reference, so they are refused there and here.
void add_baseline_keys(Registry& r) {
  add_vector<3>(r, "nbc.k1", contraction(), [](Scenario& s) -> Eigen::Vector3d& { return s.nbc.k1; });
  add_vector<2>(r, "nbc.k2", contraction(), [](Scenario& s) -> Eigen::Vector2d& { return s.nbc.k2; });
  add_vector<2>(r, "nbc.k3", contraction(), [](Scenario& s) -> Eigen::Vector2d& { return s.nbc.k3; });
  add_number(r, "nbc.k_lateral", non_negative(1e6, "a lateral steering gain", "1/m^2"),
             [](Scenario& s) -> double& { return s.nbc.k_lateral; });
  add_number(r, "nbc.prior_pose", positive(1e6, "a prior demand weight", "rad/s per m/s"),
             [](Scenario& s) -> double& { return s.nbc.prior_pose; });
  add_number(r, "nbc.prior_wheel", positive(1e6, "a prior demand weight", "A per rad/s^2"),
             [](Scenario& s) -> double& { return s.nbc.prior_wheel; });
  add_number(r, "nbc.prior_current", positive(1e6, "a prior demand weight", "V per A/s"),
             [](Scenario& s) -> double& { return s.nbc.prior_current; });
  add_ekf(r, "nbc.ekf_pose.", [](Scenario& s) -> core::EkfSettings<double>& { return s.nbc.ekf_pose; });
  add_ekf(r, "nbc.ekf_wheel.", [](Scenario& s) -> core::EkfSettings<double>& { return s.nbc.ekf_wheel; });
  add_ekf(r, "nbc.ekf_current.", [](Scenario& s) -> core::EkfSettings<double>& { return s.nbc.ekf_current; });

  add_number(r, "hosm.lambda", positive(1e6, "a sliding-surface slope", "1/s"),
             [](Scenario& s) -> double& { return s.hosm.lambda; });
  add_number(r, "hosm.k_lateral", non_negative(1e6, "a lateral steering gain", "s/m^2"),
             [](Scenario& s) -> double& { return s.hosm.k_lateral; });
  add_number(r, "hosm.wheel_bound", non_negative(1e6, "a perturbation-derivative bound", "rad/s^3"),
             [](Scenario& s) -> double& { return s.hosm.wheel_bound; });
  add_number(r, "hosm.current_bound", non_negative(1e6, "a perturbation-derivative bound", "A/s^3"),
             [](Scenario& s) -> double& { return s.hosm.current_bound; });
  add_number(r, "hosm.wheel_v_max", non_negative(1e6, "an integral-term bound", "rad/s^2"),
             [](Scenario& s) -> double& { return s.hosm.wheel_v_max; });
  add_number(r, "hosm.current_v_max", non_negative(1e6, "an integral-term bound", "A/s"),
             [](Scenario& s) -> double& { return s.hosm.current_v_max; });

  add_number(r, "pi.k_x", non_negative(1e6, "a Kanayama gain", "1/s"),
             [](Scenario& s) -> double& { return s.pi.k_x; });
  add_number(r, "pi.k_y", non_negative(1e6, "a Kanayama gain", "1/m^2"),
             [](Scenario& s) -> double& { return s.pi.k_y; });
  add_number(r, "pi.k_theta", non_negative(1e6, "a Kanayama gain", "1/m"),
             [](Scenario& s) -> double& { return s.pi.k_theta; });
  add_number(r, "pi.lambda", positive(100.0, "a closed-loop time constant", "s"),
             [](Scenario& s) -> double& { return s.pi.lambda; });
  add_number(r, "pi.tracking_time", non_negative(100.0, "a back-calculation time constant", "s"),
             [](Scenario& s) -> double& { return s.pi.tracking_time; });
  add_bool(r, "pi.feedforward", [](Scenario& s) -> bool& { return s.pi.feedforward; });
}

Registry build_registry() {
  Registry r;
  // The name ends up in one-line summaries and file headers.
  r.push_back({"name", Key{[](Scenario& s, const std::string& k, const std::string& v) {
                             const std::string t = trim(v);
                             bool printable = !t.empty();
                             for (unsigned char c : t) printable = printable && c >= 0x20 && c != 0x7f;
                             if (!printable)
                               throw ScenarioError(k + " = " + shown(v) +
                                                   " is not valid: a non-empty name on one line");
                             s.name = t;
                           },
                           [](const Scenario& s) { return s.name; }, "a non-empty name on one line"}});
  add_number(r, "T", positive(1.0, "a sampling time", "s"), [](Scenario& s) -> double& { return s.T; });
  add_number(r, "duration", positive(kMaxTime, "a run duration", "s"),
             [](Scenario& s) -> double& { return s.duration; });
  r.push_back(
      {"seed", Key{[](Scenario& s, const std::string& k, const std::string& v) { s.seed = parse_seed(k, v); },
                   [](const Scenario& s) { return std::to_string(s.seed); }, seed_range()}});
  add_pose(r, "start", [](Scenario& s) -> Eigen::Vector3d& { return s.start; });
  add_pose(r, "goal", [](Scenario& s) -> Eigen::Vector3d& { return s.goal; });

  add_params(r, "plant.", [](Scenario& s) -> core::RobotParams<double>& { return s.plant.robot; });
  add_number(r, "plant.payload", non_negative(1e5, "a payload mass", "kg"),
             [](Scenario& s) -> double& { return s.plant.payload; });
  add_number(r, "plant.u_max", positive(1e4, "a supply voltage", "V"),
             [](Scenario& s) -> double& { return s.plant.u_max; });
  add_number(r, "plant.coulomb", non_negative(1e4, "a Coulomb friction torque at each wheel", "N m"),
             [](Scenario& s) -> double& { return s.plant.imperfections.coulomb; });
  add_number(r, "plant.coulomb_speed",
             positive(1e3, "the wheel speed the friction's sign is smoothed over", "rad/s"),
             [](Scenario& s) -> double& { return s.plant.imperfections.coulomb_speed; });
  add_vector<2>(r, "plant.motor_scale",
                closed(0.5, 2.0, "the right, left motor's K_T and K_E relative to plant.*"),
                [](Scenario& s) -> Eigen::Vector2d& { return s.plant.imperfections.motor_scale; });
  add_enum<Integrator>(r, "plant.integrator", [](Scenario& s) -> Integrator& { return s.plant.integrator; },
                       {{"rk4", Integrator::kRk4}, {"euler", Integrator::kEuler}});
  {
    const Range substeps =
        with_note(whole(1.0, kMaxSubsteps, "a whole number of integration steps per control period"),
                  "at least: more where the plant's fastest mode needs them");
    r.push_back({"plant.substeps",
                 Key{[substeps](Scenario& s, const std::string& k, const std::string& v) {
                       s.plant.substeps = static_cast<int>(parse_number(k, v, substeps));
                     },
                     [](const Scenario& s) { return std::to_string(s.plant.substeps); }, substeps.text()}});
  }

  add_enum<Scalar>(r, "controller.scalar", [](Scenario& s) -> Scalar& { return s.scalar; },
                   {{"double", Scalar::kDouble}, {"float", Scalar::kFloat}});
  add_params(r, "controller.nominal.",
             [](Scenario& s) -> core::RobotParams<double>& { return s.ionc.nominal; });
  add_vector<3>(r, "controller.k1", contraction(),
                [](Scenario& s) -> Eigen::Vector3d& { return s.ionc.gains.k1; });
  add_vector<2>(r, "controller.k2", contraction(),
                [](Scenario& s) -> Eigen::Vector2d& { return s.ionc.gains.k2; });
  // IONC's configure() does not check it, but a negative steering gain turns the robot away from the
  // reference; NBC and HOSM refuse it too.
  add_number(r, "controller.k_lateral", non_negative(1e6, "a lateral steering gain", "1/m^2"),
             [](Scenario& s) -> double& { return s.ionc.gains.k_lateral; });
  // P and R of (33) are kept diagonal and equal for both wheels, as the robot is symmetric; configure() needs
  // both positive definite.
  {
    const Range weight_p = positive(1e9, "a CLF weight");
    const Range weight_r = positive(1e9, "an input weight");
    r.push_back({"controller.P",
                 Key{[weight_p](Scenario& s, const std::string& k, const std::string& v) {
                       s.ionc.law.P = Eigen::Matrix2d::Identity() * parse_number(k, v, weight_p);
                     },
                     [](const Scenario& s) { return fmt_number(s.ionc.law.P(0, 0)); }, weight_p.text()}});
    r.push_back({"controller.R",
                 Key{[weight_r](Scenario& s, const std::string& k, const std::string& v) {
                       s.ionc.law.R = Eigen::Matrix2d::Identity() * parse_number(k, v, weight_r);
                     },
                     [](const Scenario& s) { return fmt_number(s.ionc.law.R(0, 0)); }, weight_r.text()}});
  }
  add_number(r, "controller.u_max", positive(1e4, "a supply voltage", "V"),
             [](Scenario& s) -> double& { return s.ionc.u_max; });
  add_bool(r, "controller.feedforward", [](Scenario& s) -> bool& { return s.ionc.feedforward; });
  add_bool(r, "controller.predict_to_actuation",
           [](Scenario& s) -> bool& { return s.ionc.predict_to_actuation; });
  add_bool(r, "controller.twist_ahead", [](Scenario& s) -> bool& { return s.ionc.twist_ahead; });
  add_enum<core::LookAhead>(r, "controller.look_ahead",
                            [](Scenario& s) -> core::LookAhead& { return s.ionc.look_ahead; },
                            {{"predict", core::LookAhead::kPredict}, {"hold", core::LookAhead::kHold}});
  add_enum<core::InputGainModel>(r, "controller.input_gains",
                                 [](Scenario& s) -> core::InputGainModel& { return s.ionc.input_gains; },
                                 {{"euler", core::InputGainModel::kEuler},
                                  {"zoh", core::InputGainModel::kZeroOrderHold},
                                  {"printed", core::InputGainModel::kPrinted}});
  // The switches back to the paper as printed (docs/reproduction.md); structure = paper sets the identifier,
  // the fixed weights, the initial weights, the law and the lateral term together, over the keys below.
  add_enum<core::IoncStructure>(
      r, "controller.structure", [](Scenario& s) -> core::IoncStructure& { return s.ionc.structure; },
      {{"ours", core::IoncStructure::kOurs}, {"paper", core::IoncStructure::kPaper}});
  add_bool(r, "controller.known_structure",
           [](Scenario& s) -> bool& { return s.ionc.rhonn.known_structure; });
  add_enum<core::CurrentBlock>(r, "controller.current_block",
                               [](Scenario& s) -> core::CurrentBlock& { return s.ionc.current_block; },
                               {{"auto", core::CurrentBlock::kAuto},
                                {"full", core::CurrentBlock::kFull},
                                {"reduced", core::CurrentBlock::kReduced}});
  add_number(
      r, "controller.reduced_below",
      positive(100.0,
               "the armature time constant, in periods, at and below which auto reduces the current block"),
      [](Scenario& s) -> double& { return s.ionc.reduced_below; });
  add_number(r, "controller.reduced_weight",
             positive(1e6, "the reduced block's input weight relative to 1/2 g^T P g"),
             [](Scenario& s) -> double& { return s.ionc.reduced_weight; });
  add_bool(r, "controller.learning", [](Scenario& s) -> bool& { return s.ionc.rhonn.learning; });
  add_enum<bool>(r, "controller.initial_weights",
                 [](Scenario& s) -> bool& { return s.ionc.rhonn.random_initial_weights; },
                 {{"zero", false}, {"random", true}});
  add_number(r, "controller.initial_weight_bound", non_negative(1e3, "a bound on the random initial weights"),
             [](Scenario& s) -> double& { return s.ionc.rhonn.initial_weight_bound; });
  add_bool(r, "reference.limit_twist", [](Scenario& s) -> bool& { return s.limits.enabled; });
  add_enum<PlannerGeometry>(r, "planner.geometry",
                            [](Scenario& s) -> PlannerGeometry& { return s.planner_geometry; },
                            {{"axle", PlannerGeometry::kAxle}, {"rig", PlannerGeometry::kRig}});
  add_number(r, "controller.beta", positive(1e3, "a sigmoid slope"),
             [](Scenario& s) -> double& { return s.ionc.rhonn.beta; });
  for (unsigned i = 0; i < core::kNeurons; ++i) {
    const std::string p = "controller.ekf" + std::to_string(i + 1) + ".";
    add_ekf(r, p, [i](Scenario& s) -> core::EkfSettings<double>& { return s.ionc.rhonn.ekf[i]; });
  }

  add_enum<ControllerType>(r, "controller.type", [](Scenario& s) -> ControllerType& { return s.controller; },
                           {{"ionc", ControllerType::kIonc},
                            {"nbc", ControllerType::kNbc},
                            {"hosm", ControllerType::kHosm},
                            {"pi", ControllerType::kPi}});
  add_baseline_keys(r);

  // Negative planner gains steer away from the line and the goal; a zero speed never gets there.
  add_number(r, "planner.k_d", non_negative(1e6, "a line-distance gain", "rad/(m s)"),
             [](Scenario& s) -> double& { return s.planner.k_d; });
  add_number(r, "planner.k_o", non_negative(1e6, "a heading gain", "1/s"),
             [](Scenario& s) -> double& { return s.planner.k_o; });
  add_number(r, "planner.v_nominal", positive(100.0, "a cruise speed", "m/s"),
             [](Scenario& s) -> double& { return s.planner.v_nominal; });
  add_number(r, "planner.kappa_v", positive(1e6, "an approach gain", "1/s"),
             [](Scenario& s) -> double& { return s.planner.kappa_v; });
  add_number(r, "planner.omega_max", positive(1e3, "a turn-rate bound", "rad/s"),
             [](Scenario& s) -> double& { return s.planner.omega_max; });
  add_number(r, "planner.goal_tolerance", non_negative(1e3, "an arrival radius", "m"),
             [](Scenario& s) -> double& { return s.planner.goal_tolerance; });
  add_enum<core::PlannerType>(r, "planner.type",
                              [](Scenario& s) -> core::PlannerType& { return s.planner.type; },
                              {{"paper", core::PlannerType::kPaper}, {"pose", core::PlannerType::kPose}});
  // The pose planner's gains (planner.type = pose); zero gamma or k never converges.
  add_number(r, "planner.pose.gamma", positive(1e3, "a speed gain", "1/s"),
             [](Scenario& s) -> double& { return s.planner.pose.gamma; });
  add_number(r, "planner.pose.k", positive(1e3, "a bearing gain", "1/s"),
             [](Scenario& s) -> double& { return s.planner.pose.k; });
  add_number(r, "planner.pose.h", positive(1e3, "a goal-bearing weight"),
             [](Scenario& s) -> double& { return s.planner.pose.h; });
  add_number(r, "planner.pose.heading_tolerance", non_negative(3.2, "an arrival heading error", "rad"),
             [](Scenario& s) -> double& { return s.planner.pose.heading_tolerance; });

  add_number(r, "reference.v_max", positive(100.0, "a speed limit", "m/s"),
             [](Scenario& s) -> double& { return s.limits.v_max; });
  add_number(r, "reference.omega_max", positive(1e3, "a turn-rate limit", "rad/s"),
             [](Scenario& s) -> double& { return s.limits.omega_max; });
  add_number(r, "reference.wheel_speed_max", positive(1e4, "a wheel-speed limit", "rad/s"),
             [](Scenario& s) -> double& { return s.limits.wheel_speed_max; });
  add_number(r, "reference.wheel_accel_max", positive(1e6, "a wheel-acceleration limit", "rad/s^2"),
             [](Scenario& s) -> double& { return s.limits.wheel_accel_max; });

  add_number(r, "divergence.position", positive(1e3, "a pose-error bound", "m"),
             [](Scenario& s) -> double& { return s.divergence.position; });
  add_number(r, "divergence.heading", positive(1e3, "a heading-error bound", "rad"),
             [](Scenario& s) -> double& { return s.divergence.heading; });
  add_number(r, "divergence.hold", non_negative(kMaxTime, "a time beyond the bound", "s"),
             [](Scenario& s) -> double& { return s.divergence.hold; });
  add_bool(r, "divergence.enabled", [](Scenario& s) -> bool& { return s.divergence.enabled; });

  add_number(r, "noise.pose", non_negative(100.0, "a standard deviation", "m (x, y) and rad (theta)"),
             [](Scenario& s) -> double& { return s.noise.pose; });
  add_number(r, "noise.wheel_speed", non_negative(1e4, "a standard deviation", "rad/s"),
             [](Scenario& s) -> double& { return s.noise.wheel_speed; });
  add_number(r, "noise.current", non_negative(1e4, "a standard deviation", "A"),
             [](Scenario& s) -> double& { return s.noise.current; });

  add_number(r, "disturbance.pulse_start", time_of_run(),
             [](Scenario& s) -> double& { return s.disturbance.pulse_start; });
  add_number(r, "disturbance.pulse_duration", with_note(time_of_run("a duration"), "0: no pulse"),
             [](Scenario& s) -> double& { return s.disturbance.pulse_duration; });
  add_vector<2>(r, "disturbance.pulse_torque", closed(-1e6, 1e6, "a torque", "N m"),
                [](Scenario& s) -> Eigen::Vector2d& { return s.disturbance.pulse_torque; });
  add_number(r, "disturbance.noise", non_negative(1e6, "a standard deviation", "N m"),
             [](Scenario& s) -> double& { return s.disturbance.noise; });

  add_enum<ReferenceMode>(r, "references", [](Scenario& s) -> ReferenceMode& { return s.references; },
                          {{"vision", ReferenceMode::kVision}, {"truth", ReferenceMode::kTruth}});
  add_number(r, "vision.rate", closed(0.01, 1e4, "a frame rate", "frames/s"),
             [](Scenario& s) -> double& { return s.vision.rate; });
  // 8-bit images: a larger standard deviation saturates every pixel.
  add_number(r, "vision.noise", non_negative(255.0, "a standard deviation", "grey levels"),
             [](Scenario& s) -> double& { return s.vision.noise; });
  add_number(r, "vision.gain", positive(100.0, "a relative brightness"),
             [](Scenario& s) -> double& { return s.vision.gain; });
  add_number(r, "vision.focal_px", positive(1e5, "a focal length", "px"),
             [](Scenario& s) -> double& { return s.vision.focal_px; });
  add_number(r, "vision.baseline", positive(100.0, "a stereo baseline", "m"),
             [](Scenario& s) -> double& { return s.vision.baseline; });
  add_number(r, "vision.lost_start", time_of_run(),
             [](Scenario& s) -> double& { return s.vision.lost_start; });
  add_number(r, "vision.lost_duration", with_note(time_of_run("a duration"), "0: never"),
             [](Scenario& s) -> double& { return s.vision.lost_duration; });
  // 0 would brake between any two camera frames.
  add_number(r, "vision.reference_timeout", positive(kMaxTime, "a timeout", "s"),
             [](Scenario& s) -> double& { return s.vision.reference_timeout; });
  add_bool(r, "vision.require_equal_counts",
           [](Scenario& s) -> bool& { return s.vision.require_equal_counts; });
  add_number(r, "vision.search_rate",
             with_note(closed(-10.0, 10.0, "a search turn rate", "rad/s"), "0: no search"),
             [](Scenario& s) -> double& { return s.vision.search_rate; });
  add_number(r, "vision.search_turn", non_negative(100.0, "a search angle", "rad"),
             [](Scenario& s) -> double& { return s.vision.search_turn; });
  add_number(r, "vision.bridge_distance",
             with_note(non_negative(1e3, "an odometry path length", "m"), "0: no odometry bridge"),
             [](Scenario& s) -> double& { return s.vision.bridge_distance; });
  add_number(r, "vision.bridge_time",
             with_note(non_negative(kMaxTime, "a duration", "s"), "0: no odometry bridge"),
             [](Scenario& s) -> double& { return s.vision.bridge_time; });
  // The board stands in front of the goal unless x, y or facing place it. x and y cover any goal (|x|, |y| <=
  // 1e6) plus the distance, since validate_scenario() checks the placement in effect.
  add_number(r, "vision.target.distance", positive(1e3, "a distance beyond the goal", "m"),
             [](Scenario& s) -> double& { return s.vision.target.distance; });
  add_target_component(r, "vision.target.x", closed(-2e6, 2e6, "a position", "m"), 0, &TargetSettings::x,
                       &TargetSettings::x_set);
  add_target_component(r, "vision.target.y", closed(-2e6, 2e6, "a position", "m"), 1, &TargetSettings::y,
                       &TargetSettings::y_set);
  add_target_component(r, "vision.target.facing", closed(-7.0, 7.0, "a heading", "rad"), 2,
                       &TargetSettings::facing, &TargetSettings::facing_set);

  add_number(r, "bus.loss", probability(), [](Scenario& s) -> double& { return s.bus.loss; });
  add_number(r, "bus.corruption", probability(), [](Scenario& s) -> double& { return s.bus.corruption; });
  add_number(r, "bus.duplication", probability(), [](Scenario& s) -> double& { return s.bus.duplication; });
  add_number(r, "bus.reorder", probability(), [](Scenario& s) -> double& { return s.bus.reorder; });
  add_number(r, "bus.latency_us", non_negative(1e6, "a latency", "us"),
             [](Scenario& s) -> double& { return s.bus.latency_us; });
  add_number(r, "bus.jitter_us", non_negative(1e6, "a delay spread", "us"),
             [](Scenario& s) -> double& { return s.bus.jitter_us; });
  add_number(r, "bus.bus_off_start", time_of_run(),
             [](Scenario& s) -> double& { return s.bus.bus_off_start; });
  add_number(r, "bus.bus_off_duration", with_note(time_of_run("a duration"), "0: never"),
             [](Scenario& s) -> double& { return s.bus.bus_off_duration; });
  // The sender's period is a 32-bit count of microseconds.
  add_number(r, "bus.reference_rate", closed(0.01, 1e4, "a frame rate", "frames/s"),
             [](Scenario& s) -> double& { return s.bus.reference_rate; });
  add_number(r, "bus.reference_stop_at", with_note(time_of_run(), "0: never"),
             [](Scenario& s) -> double& { return s.bus.reference_stop_at; });
  add_number(r, "bus.reference_resume_at", with_note(time_of_run(), "0: never"),
             [](Scenario& s) -> double& { return s.bus.reference_resume_at; });
  add_number(r, "bus.enable_at", time_of_run(), [](Scenario& s) -> double& { return s.bus.enable_at; });
  add_number(r, "bus.clear_at", with_note(time_of_run(), "0: never"),
             [](Scenario& s) -> double& { return s.bus.clear_at; });
  add_number(r, "bus.estop_at", with_note(time_of_run(), "0: never"),
             [](Scenario& s) -> double& { return s.bus.estop_at; });
  add_number(r, "bus.counts_per_rev", positive(1e9, "an encoder resolution", "counts per wheel revolution"),
             [](Scenario& s) -> double& { return s.bus.counts_per_rev; });
  // The task's odometry resolves a coarse count by the drive's wheel speed (docs/drives.md, "Odometry").
  add_bool(r, "odometry.sub_count", [](Scenario& s) -> bool& { return s.bus.sub_count; });
  // The event loop counts whole microseconds.
  add_number(r, "bus.micro_step_us", whole(1.0, 1e6, "a whole number of microseconds", "us"),
             [](Scenario& s) -> double& { return s.bus.micro_step_us; });
  add_number(r, "bus.controller_phase_us", whole(0.0, 1e6, "a whole number of microseconds", "us"),
             [](Scenario& s) -> double& { return s.bus.controller_phase_us; });
  add_number(r, "bus.sync_deadline_us", whole(1.0, 1e6, "a whole number of microseconds", "us"),
             [](Scenario& s) -> double& { return s.bus.sync_deadline_us; });
  add_bool(r, "drive.sync", [](Scenario& s) -> bool& { return s.drive.sync; });
  add_vesc_keys(r);
  for (const char* node : {"controller", "drive", "vision"}) {
    const std::string n = node;
    auto clock_of = [n](Scenario& s) -> ClockSettings& {
      return n == "controller" ? s.clock.controller : n == "drive" ? s.clock.drive : s.clock.vision;
    };
    add_number(r, "clock." + n + ".offset_us", whole(0.0, 1e7, "a clock offset", "us"),
               [clock_of](Scenario& s) -> double& { return clock_of(s).offset_us; });
    // Crystal oscillators are within tens of ppm; an RC oscillator within a few per cent.
    add_number(r, "clock." + n + ".rate", closed(-0.1, 0.1, "a fractional frequency error"),
               [clock_of](Scenario& s) -> double& { return clock_of(s).rate; });
    add_number(r, "clock." + n + ".jitter_us", non_negative(1e4, "a timer jitter", "us"),
               [clock_of](Scenario& s) -> double& { return clock_of(s).jitter_us; });
  }
  return r;
}

const Registry& registry() {
  static const Registry r = build_registry();
  return r;
}

const Key* find_key(const std::string& key) {
  for (const auto& [name, k] : registry())
    if (name == key) return &k;
  return nullptr;
}

[[noreturn]] void unknown_key(const std::string& key) {
  throw ScenarioError("unknown scenario key '" + key + "' (diffbot-sim --list-keys shows them all)");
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

/// x is n times m for a whole n >= 1, to rounding.
bool whole_multiple(double x, double m) {
  const double q = x / m;
  const double n = std::round(q);
  return n >= 1.0 && std::abs(q - n) <= 1e-9 * n;
}

/// The bus event loop steps whole micro steps: the control period, the controller's phase and the bench
/// node's one-shot commands must fall on them, or they silently never happen.
void validate_bus_timing(const Scenario& s) {
  const double micro = s.bus.micro_step_us;
  const std::string micro_text = "bus.micro_step_us = " + fmt_number(micro) + " us";
  const double period_us = s.T * 1e6;
  if (!whole_multiple(period_us, micro))
    throw ScenarioError("T = " + fmt_number(s.T) + " s is not a whole multiple of " + micro_text +
                        ": the virtual bus runs the control period in micro steps");
  const double phase = s.bus.controller_phase_us;
  if (phase != 0.0 && !whole_multiple(phase, micro))
    throw ScenarioError("bus.controller_phase_us = " + fmt_number(phase) + " us is not a whole multiple of " +
                        micro_text);
  if (!(phase < std::round(period_us)))
    throw ScenarioError("bus.controller_phase_us = " + fmt_number(phase) + " us is not less than T = " +
                        fmt_number(s.T) + " s: the control tick would never run");
  if (s.drive.sync && !(s.bus.sync_deadline_us < std::round(period_us)))
    throw ScenarioError("bus.sync_deadline_us = " + fmt_number(s.bus.sync_deadline_us) +
                        " us is not less than T = " + fmt_number(s.T) +
                        " s: the synchronous cycle would compute after the next period's Sync");
  for (const auto& [key, at] : {std::pair<const char*, double>{"bus.clear_at", s.bus.clear_at},
                                std::pair<const char*, double>{"bus.estop_at", s.bus.estop_at}}) {
    if (at > 0.0 && !whole_multiple(at * 1e6, micro))
      throw ScenarioError(std::string(key) + " = " + fmt_number(at) + " s is not a whole multiple of " +
                          micro_text + ": the bench node would never send it");
  }
  if (s.bus.reference_stop_at > 0.0 && s.bus.reference_resume_at > 0.0 &&
      !(s.bus.reference_resume_at > s.bus.reference_stop_at))
    throw ScenarioError("bus.reference_resume_at = " + fmt_number(s.bus.reference_resume_at) +
                        " s is not after bus.reference_stop_at = " + fmt_number(s.bus.reference_stop_at) +
                        " s: the reference sender would never go silent");
}

/// The VESC link's settings together (with drive.protocol = vesc only: the native run does not use them).
void validate_vesc(const Scenario& s) {
  if (s.drive.protocol != app::DriveProtocol::kVesc) return;
  const VescSettings& v = s.drive.vesc;
  if (v.right_id == v.left_id)
    throw ScenarioError("drive.vesc.right_id = drive.vesc.left_id = " + fmt_number(v.right_id) +
                        ": the two VESCs need different controller ids");
  if (!(v.vin_min < v.vin_max))
    throw ScenarioError("drive.vesc.vin_min = " + fmt_number(v.vin_min) +
                        " V is not below drive.vesc.vin_max = " + fmt_number(v.vin_max) + " V");
  if (v.vin_source == app::VinSource::kFixed && !(v.vin >= v.vin_min && v.vin <= v.vin_max))
    throw ScenarioError("drive.vesc.vin = " + fmt_number(v.vin) +
                        " V with drive.vesc.vin_source = fixed is outside [" + fmt_number(v.vin_min) + ", " +
                        fmt_number(v.vin_max) +
                        "] V (drive.vesc.vin_min, drive.vesc.vin_max): the task would refuse its own supply");
}

/// Every controller, in both scalars the runs use, must accept the settings it would be built from: a run
/// or a campaign may pick any of them, and the firmware task runs in float32.
template <typename S>
void validate_controllers(const Scenario& s) {
  const char* scalar = std::is_same_v<S, float> ? "float32" : "double";
  {
    // IONC's fixed input weights come from the nominal drive model and T together, which no per-key range
    // can rule out (e.g. the ZOH exponential of a very fast electrical pole).
    const core::IoncSettings<S> is = ionc_settings<S>(s);
    const core::InputGains<S> g = core::nominal_input_gains(is.nominal, is.T, is.input_gains);
    if (!g.w2.allFinite() || !(g.w3.array() > S(0)).all() || !(std::abs(g.w2.determinant()) > S(0)))
      throw ScenarioError("controller.nominal.* with T = " + fmt_number(s.T) +
                          " s and controller.input_gains = " + find_key("controller.input_gains")->get(s) +
                          " give IONC input gains it cannot use in " + scalar +
                          " (non-finite, singular or not positive)");
  }
  // IONC's experiments run in double only (controller_dispatch.hpp): refused for a float run, not judged in
  // float for a double one.
  const bool experiment = !core::ionc_product_switches(ionc_settings<S>(s));
  if constexpr (!std::is_same_v<S, IoncExperimentScalar>) {
    if (experiment && s.scalar != Scalar::kDouble && s.controller == ControllerType::kIonc)
      throw ScenarioError(
          std::string("controller.scalar = float runs IONC as flashed: its experiment switches (") +
          kIoncExperimentKeys + ") need controller.scalar = double");
  }
  for (ControllerType t : all_controllers()) {
    if constexpr (!std::is_same_v<S, IoncExperimentScalar>) {
      if (experiment && t == ControllerType::kIonc) continue;
    }
    Scenario one = s;
    one.controller = t;
    const bool ok =
        dispatch_controller<S>(one, []<class C>(std::type_identity<C>, const typename C::Settings& cs) {
          C c;
          return c.configure(cs);
        });
    if (!ok) {
      const std::string own = t == ControllerType::kIonc ? "controller" : controller_name(t);
      throw ScenarioError(std::string("controller.type = ") + controller_name(t) +
                          " refuses its settings in " + scalar +
                          " (T, controller.u_max, controller.nominal.* and " + own + ".*)");
    }
  }
}

}  // namespace

void set_scenario_key(Scenario& s, const std::string& key, const std::string& value) {
  const Key* k = find_key(key);
  if (k == nullptr) unknown_key(key);
  k->set(s, key, value);
}

void load_scenario_file(Scenario& s, const std::string& path) {
  YAML::Node root;
  try {
    root = config::load_yaml_file(path, "scenario file");
  } catch (const config::YamlFileError& e) {
    throw ScenarioError(e.what());
  }
  if (!root.IsMap()) throw ScenarioError("scenario file '" + path + "': top level must be a map of keys");
  std::vector<std::pair<std::string, std::string>> entries;
  flatten(root, "", entries, path);
  // "plant.R: 1" and "plant: {R: 2}" are one key written twice.
  std::set<std::string> seen;
  for (const auto& entry : entries) {
    if (!seen.insert(entry.first).second)
      throw ScenarioError(path + ": key '" + entry.first + "' given twice; each key may appear once");
  }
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

void validate_scenario(const Scenario& s) {
  // Each key's own range, with set()'s messages: its printed value reads back exactly.
  Scenario copy = s;
  for (const auto& [name, k] : registry()) k.set(copy, name, k.get(s));

  const double ticks = s.duration / s.T;
  if (!(std::round(ticks) >= 1.0 && std::round(ticks) <= kMaxTicks))
    throw ScenarioError("duration = " + fmt_number(s.duration) + " s and T = " + fmt_number(s.T) +
                        " s give " + fmt_number(std::round(ticks)) + " control ticks: a run has 1 to " +
                        fmt_number(kMaxTicks));
  validate_bus_timing(s);
  validate_vesc(s);
  (void)odometry_settings(s);  // bus.counts_per_rev against reference.wheel_speed_max and T
  try {
    const Plant plant(s.plant);
    // The integrator follows the plant's fastest mode; one it cannot follow within the substep limit is
    // refused here rather than left to turn the state into NaN.
    if (plant.steps_per_period(s.T) > kMaxSubsteps)
      throw ScenarioError("the plant's fastest mode (" + fmt_number(std::round(plant.fastest_rate())) +
                          " 1/s, from plant.La, plant.Ra and the motor constants) needs more than " +
                          fmt_number(kMaxSubsteps) + " integration steps per T = " + fmt_number(s.T) +
                          " s: it cannot be simulated");
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(std::string("the plant refuses its settings: ") + e.what());
  }
  validate_controllers<double>(s);
  validate_controllers<float>(s);
}

std::vector<std::pair<std::string, std::string>> scenario_keys(const Scenario& s) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [name, k] : registry()) out.emplace_back(name, k.get(s));
  return out;
}

std::string scenario_key_range(const std::string& key) {
  const Key* k = find_key(key);
  if (k == nullptr) unknown_key(key);
  return k->range;
}

Eigen::Vector3d parse_vector3(const std::string& what, const std::string& text) {
  const auto l = parse_list(what, text, 3, "three finite numbers x, y, theta");
  return {l[0], l[1], l[2]};
}

namespace {

/// A decimal integer in [lo, hi], surrounding blanks allowed; anything else names `what` and `range`.
std::uint64_t parse_unsigned(const std::string& what, const std::string& text, std::uint64_t lo,
                             std::uint64_t hi, const std::string& range) {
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
  if (v < lo || v > hi) bad_value(what, text, "is out of range", range);
  return v;
}

}  // namespace

std::uint64_t parse_seed(const std::string& what, const std::string& text) {
  return parse_unsigned(what, text, 0, std::numeric_limits<std::uint64_t>::max(), seed_range());
}

unsigned parse_count(const std::string& what, const std::string& text, unsigned lo, unsigned hi) {
  const std::string range = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return static_cast<unsigned>(parse_unsigned(what, text, lo, hi, range));
}

}  // namespace diffbot::sim
