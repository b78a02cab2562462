#pragma once
/// The robot profile: everything the firmware must know about the robot it drives (geometry, masses and
/// inertias, motors and gears, damping, supply, encoder, wheel signs, current limit, reference limits), one
/// table of fields with their valid ranges, the defaults a profile that gives only r, R and u_max starts
/// from, and the limits derived from the rest. docs/robot_profile.md.
///
/// Plain data and pure functions: fixed size, no allocation, no exceptions; the board validates a profile
/// with the same table the host's YAML reader uses.

#include <array>
#include <cmath>
#include <cstdint>

#include "diffbot/core/robot_params.hpp"

namespace diffbot::core {

/// Version of the profile's layout (the YAML files' `schema:` and the stored block's header).
inline constexpr std::uint16_t kRobotProfileSchema = 1;

/// The fields, in the order of the table below and of a serialised profile.
enum class ProfileField : std::uint8_t {
  kR,
  kD,
  kRadius,
  kMc,
  kMw,
  kIc,
  kIw,
  kIm,
  kRa,
  kLa,
  kKE,
  kN,
  kKT,
  kD11,
  kD22,
  kUMax,
  kCountsPerRev,
  kRightSign,
  kLeftSign,
  kCurrentLimit,
  kVMax,
  kOmegaMax,
  kWheelSpeedMax,
  kWheelAccelMax,
  kCount
};
inline constexpr std::size_t kProfileFields = static_cast<std::size_t>(ProfileField::kCount);

/// One field: its YAML name under `robot:`, its valid range and what it is. Ranges are wider than any
/// realistic robot (docs/robot_profile.md); a sign is -1 or +1.
struct ProfileFieldInfo {
  const char* name;
  double min;
  double max;
  const char* unit;
  const char* what;
  bool required;  ///< a profile without it is refused (the tape-measure-and-battery-label fields)
  bool sign;      ///< the value is -1 or +1
};

inline constexpr std::array<ProfileFieldInfo, kProfileFields> kProfileFieldTable = {{
    {"R", 0.02, 5.0, "m", "half track (wheel to robot centre)", true, false},
    {"d", 0.0, 2.0, "m", "centre of mass ahead of the wheel axle", false, false},
    {"r", 0.01, 1.0, "m", "wheel radius", true, false},
    {"mc", 0.1, 2000.0, "kg", "body mass", false, false},
    {"mw", 0.0, 200.0, "kg", "mass of a wheel with its motor", false, false},
    {"Ic", 1e-5, 5000.0, "kg m^2", "body inertia about the vertical axis", false, false},
    {"Iw", 0.0, 100.0, "kg m^2", "wheel inertia about its axle (reflected rotor inertia included)", false,
     false},
    {"Im", 0.0, 100.0, "kg m^2", "wheel inertia about a diameter", false, false},
    {"Ra", 1e-3, 1000.0, "Ohm", "armature resistance", false, false},
    {"La", 1e-6, 10.0, "H", "armature inductance", false, false},
    {"KE", 1e-5, 100.0, "V s/rad", "back-EMF constant (motor side)", false, false},
    {"N", 1.0, 1e4, "", "gear ratio (motor turns per wheel turn)", false, false},
    {"KT", 1e-5, 100.0, "N m/A", "torque constant (motor side)", false, false},
    {"d11", 0.0, 1000.0, "N m s/rad", "right wheel viscous damping", false, false},
    {"d22", 0.0, 1000.0, "N m s/rad", "left wheel viscous damping", false, false},
    {"u_max", 1.0, 1000.0, "V", "supply voltage", true, false},
    {"counts_per_rev", 1.0, 1e9, "counts", "encoder counts per wheel turn", false, false},
    {"right_sign", -1.0, 1.0, "", "right motor direction per forward wheel direction", false, true},
    {"left_sign", -1.0, 1.0, "", "left motor direction per forward wheel direction", false, true},
    {"current_limit", 0.01, 1000.0, "A", "motor current limit", false, false},
    {"v_max", 1e-3, 20.0, "m/s", "reference speed limit", false, false},
    {"omega_max", 1e-3, 100.0, "rad/s", "reference turn-rate limit", false, false},
    {"wheel_speed_max", 1e-3, 1e4, "rad/s", "reference wheel-speed limit", false, false},
    {"wheel_accel_max", 1e-3, 1e6, "rad/s^2", "reference wheel-acceleration limit", false, false},
}};

[[nodiscard]] constexpr const ProfileFieldInfo& field_info(ProfileField f) {
  return kProfileFieldTable[static_cast<std::size_t>(f)];
}

/// The field of that YAML name, or kCount.
[[nodiscard]] constexpr ProfileField profile_field(const char* name) {
  for (std::size_t i = 0; i < kProfileFields; ++i) {
    const char* a = kProfileFieldTable[i].name;
    const char* b = name;
    while (*a != '\0' && *a == *b) {
      ++a;
      ++b;
    }
    if (*a == '\0' && *b == '\0') return static_cast<ProfileField>(i);
  }
  return ProfileField::kCount;
}

/// Reference limits the task enforces on the commanded twist (TwistLimits' robot-dependent part).
template <typename S>
struct RobotLimits {
  S v_max = S(0);            ///< [m/s]
  S omega_max = S(0);        ///< [rad/s]
  S wheel_speed_max = S(0);  ///< [rad/s]
  S wheel_accel_max = S(0);  ///< [rad/s^2]
};

template <typename S>
struct RobotProfile {
  RobotParams<S> params{};
  S u_max = S(24);
  S counts_per_rev = S(4096.0 * 62.55);
  S right_sign = S(1);
  S left_sign = S(1);
  S current_limit = S(12);  ///< the task's overcurrent threshold (app::TaskConfig's default)
  RobotLimits<S> limits{S(0.5), S(1.0), S(12.0), S(20.0)};
  /// Bit i set: field i was given by the profile; clear: it holds a default (geometry_defaults(), or the
  /// limits derived by derive_limits()).
  std::uint32_t given = 0;

  [[nodiscard]] constexpr bool has(ProfileField f) const { return (given >> static_cast<unsigned>(f)) & 1u; }
  constexpr void mark(ProfileField f) { given |= 1u << static_cast<unsigned>(f); }
};

/// The value of field f.
template <typename S>
[[nodiscard]] constexpr S& profile_value(RobotProfile<S>& p, ProfileField f) {
  switch (f) {
    case ProfileField::kR:
      return p.params.R;
    case ProfileField::kD:
      return p.params.d;
    case ProfileField::kRadius:
      return p.params.r;
    case ProfileField::kMc:
      return p.params.mc;
    case ProfileField::kMw:
      return p.params.mw;
    case ProfileField::kIc:
      return p.params.Ic;
    case ProfileField::kIw:
      return p.params.Iw;
    case ProfileField::kIm:
      return p.params.Im;
    case ProfileField::kRa:
      return p.params.Ra;
    case ProfileField::kLa:
      return p.params.La;
    case ProfileField::kKE:
      return p.params.KE;
    case ProfileField::kN:
      return p.params.N;
    case ProfileField::kKT:
      return p.params.KT;
    case ProfileField::kD11:
      return p.params.d11;
    case ProfileField::kD22:
      return p.params.d22;
    case ProfileField::kUMax:
      return p.u_max;
    case ProfileField::kCountsPerRev:
      return p.counts_per_rev;
    case ProfileField::kRightSign:
      return p.right_sign;
    case ProfileField::kLeftSign:
      return p.left_sign;
    case ProfileField::kCurrentLimit:
      return p.current_limit;
    case ProfileField::kVMax:
      return p.limits.v_max;
    case ProfileField::kOmegaMax:
      return p.limits.omega_max;
    case ProfileField::kWheelSpeedMax:
      return p.limits.wheel_speed_max;
    case ProfileField::kWheelAccelMax:
    case ProfileField::kCount:
      break;
  }
  return p.limits.wheel_accel_max;
}

template <typename S>
[[nodiscard]] constexpr S profile_value(const RobotProfile<S>& p, ProfileField f) {
  return profile_value(const_cast<RobotProfile<S>&>(p), f);
}

/// The profile in another scalar, field by field (the field table covers every value), with the same given
/// bits.
template <typename T, typename S>
[[nodiscard]] constexpr RobotProfile<T> cast_profile(const RobotProfile<S>& p) {
  RobotProfile<T> out;
  for (std::size_t i = 0; i < kProfileFields; ++i) {
    const auto f = static_cast<ProfileField>(i);
    profile_value(out, f) = static_cast<T>(profile_value(p, f));
  }
  out.given = p.given;
  return out;
}

/// True when v is a valid value of field f (finite, inside the table's range; a sign is exactly -1 or +1).
/// The table's bounds are finite, so the comparisons refuse NaN and the infinities. constexpr: the board's
/// build-time profile is range-checked with it in static_asserts.
[[nodiscard]] constexpr bool in_range(ProfileField f, double v) {
  const ProfileFieldInfo& info = field_info(f);
  if (info.sign) return v == -1.0 || v == 1.0;
  return v >= info.min && v <= info.max;
}

/// The first field whose value is out of range, or kCount when every field is valid. O(fields).
template <typename S>
[[nodiscard]] constexpr ProfileField first_invalid_field(const RobotProfile<S>& p) {
  for (std::size_t i = 0; i < kProfileFields; ++i) {
    const auto f = static_cast<ProfileField>(i);
    if (!in_range(f, static_cast<double>(profile_value(p, f)))) return f;
  }
  return ProfileField::kCount;
}

/// Steady wheel speed [rad/s] at the full supply on both wheels, straight ahead: model (1) at rest in
/// nu and i, 0 = -d nu + N K_T i and 0 = u - R_a i - N K_E nu.
template <typename S>
[[nodiscard]] constexpr S free_wheel_speed(const RobotProfile<S>& p) {
  const RobotParams<S>& m = p.params;
  const S d = m.d11 > m.d22 ? m.d11 : m.d22;
  return m.N * m.KT * p.u_max / (m.Ra * d + m.N * m.N * m.KT * m.KE);
}

/// Wheel acceleration [rad/s^2] from rest at the full supply (or the current limit), straight ahead:
/// (m11 + m12) nu_dot = N K_T i with i = min(u_max / R_a, current_limit).
template <typename S>
[[nodiscard]] constexpr S stall_wheel_acceleration(const RobotProfile<S>& p) {
  const RobotParams<S>& m = p.params;
  const InertiaEntries<S> M = inertia_entries(m);
  const S stall = p.u_max / m.Ra;
  const S i = stall < p.current_limit ? stall : p.current_limit;
  return m.N * m.KT * i / (M.m11 + M.m12);
}

/// The stall acceleration straight ahead at u_max [m/s^2] that geometry_defaults() assume (the geometric
/// middle of real robots' 2-20 m/s^2), and the weakest of that range.
inline constexpr double kDesignStallAcceleration = 6.3;
inline constexpr double kWeakestStallAcceleration = 2.0;

/// Reference limits from the motors and the supply, for the fields the profile does not give
/// (docs/robot_profile.md): the wheels up to 60 % of their free speed (the rest is the controller's
/// headroom), the robot's speed up to 75 % of that and its turn rate to half of it, the wheel acceleration to
/// half of the stall acceleration. A profile that gives no R_a or no K_T does not say how strong its motors
/// are: its wheel acceleration is limited as for the weakest plausible ones, which any robot can follow.
template <typename S>
constexpr void derive_limits(RobotProfile<S>& p) {
  const S nu_free = free_wheel_speed(p);
  const S wheel = S(0.6) * nu_free;
  if (!p.has(ProfileField::kWheelSpeedMax)) p.limits.wheel_speed_max = wheel;
  const S nu = p.limits.wheel_speed_max;
  if (!p.has(ProfileField::kVMax)) p.limits.v_max = S(0.75) * p.params.r * nu;
  if (!p.has(ProfileField::kOmegaMax)) p.limits.omega_max = S(0.5) * p.params.r * nu / p.params.R;
  const bool motor_known = p.has(ProfileField::kRa) && p.has(ProfileField::kKT);
  const S strength = motor_known ? S(1) : S(kWeakestStallAcceleration / kDesignStallAcceleration);
  if (!p.has(ProfileField::kWheelAccelMax))
    p.limits.wheel_accel_max = S(0.5) * strength * stall_wheel_acceleration(p);
}

/// A robot known only by its wheel radius r, half track R and supply u_max (the user's tape measure and
/// battery label): the rest of model (1) from a design point in the middle of the realistic range
/// (docs/robot_profile.md): free speed 1.5 m/s and stall acceleration 6.3 m/s^2 at u_max, La/Ra = 1 ms,
/// K_T = K_E, 10 kg with the body a square of side 2R, the centre of mass on the axle, wheel damping 2 % of
/// the back-EMF's. Only the three given fields are marked given.
template <typename S>
[[nodiscard]] constexpr RobotProfile<S> geometry_defaults(S r, S R, S u_max) {
  RobotProfile<S> p;
  RobotParams<S>& m = p.params;
  m.r = r;
  m.R = R;
  p.u_max = u_max;
  const S mass = S(10), v_free = S(1.5), a_stall = S(kDesignStallAcceleration), tau_e = S(1e-3);
  m.mw = S(0.05) * mass;
  m.mc = mass - S(2) * m.mw;
  m.d = S(0);
  m.Ic = m.mc * (S(8) * R * R) / S(12);  // a square of side 2R
  m.Iw = S(0.5) * m.mw * r * r;
  m.Im = S(0.25) * m.mw * r * r;
  m.N = S(30);
  const S nu_free = v_free / r;
  const S nke = u_max / nu_free;  // N K_E: back-EMF at the free speed takes the whole supply
  m.KE = nke / m.N;
  m.KT = m.KE;
  // Straight stall: 2 N K_T i_s / r = m a_s  ->  i_s, and R_a = u_max / i_s.
  const S i_stall = mass * a_stall * r / (S(2) * m.N * m.KT);
  m.Ra = u_max / i_stall;
  m.La = tau_e * m.Ra;
  m.d11 = m.d22 = S(0.02) * nke * m.N * m.KT / m.Ra;
  p.current_limit = i_stall;
  p.counts_per_rev = S(4096) * m.N;
  p.given = 0;
  p.mark(ProfileField::kRadius);
  p.mark(ProfileField::kR);
  p.mark(ProfileField::kUMax);
  return p;
}

/// A profile as written: the given fields' values (in table order; a field not given holds 0) and their
/// bits. What the YAML reader collects before completing it, and what the board's build-time profile holds
/// (the header CMake generates from DIFFBOT_ROBOT, docs/firmware.md).
struct GivenProfile {
  const char* name = "";
  const char* file = "";
  std::array<double, kProfileFields> value{};
  std::uint32_t given = 0;
};

/// The first required field missing from the given bits, or kCount.
[[nodiscard]] constexpr ProfileField missing_required_field(std::uint32_t given) {
  for (std::size_t i = 0; i < kProfileFields; ++i)
    if (kProfileFieldTable[i].required && !((given >> i) & 1u)) return static_cast<ProfileField>(i);
  return ProfileField::kCount;
}

/// The whole profile from the given fields: geometry_defaults() from r, R and u_max, the given fields over
/// them, derive_limits() for the limits not given. The host's YAML reader runs this same function, and the
/// board evaluates it at compile time on its build-time profile (diffbot/app/build_profile.hpp); the caller
/// checks the result with first_invalid_field(). Needs the required fields (missing_required_field()).
template <typename S>
[[nodiscard]] constexpr RobotProfile<S> complete_profile(const GivenProfile& g) {
  const auto at = [&](ProfileField f) { return static_cast<S>(g.value[static_cast<std::size_t>(f)]); };
  RobotProfile<S> p =
      geometry_defaults(at(ProfileField::kRadius), at(ProfileField::kR), at(ProfileField::kUMax));
  for (std::size_t i = 0; i < kProfileFields; ++i) {
    if (!((g.given >> i) & 1u)) continue;
    const auto f = static_cast<ProfileField>(i);
    profile_value(p, f) = at(f);
    p.mark(f);
  }
  derive_limits(p);
  return p;
}

}  // namespace diffbot::core
