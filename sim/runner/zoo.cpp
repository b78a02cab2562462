#include "runner/zoo.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>

#include "runner/campaign.hpp"
#include "runner/report.hpp"
#include "runner/table1.hpp"
#include "scenario/robot_profiles.hpp"
#include "scenario/scenario_keys.hpp"

namespace diffbot::sim {

namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
double log_uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::exp(uniform(rng, std::log(lo), std::log(hi)));
}

constexpr std::array<ZooMode, 3> kModes = {ZooMode::kExact, ZooMode::kGeometry, ZooMode::kGeometryNoLearn};
constexpr std::array<ZooScenario, 2> kScenarios = {ZooScenario::kPaper, ZooScenario::kFast};

/// The robot drawn once: model (1)'s parameters from the design figures.
ZooRobot draw_once(std::mt19937_64& rng, unsigned index) {
  ZooRobot z;
  z.index = index;
  z.mass = log_uniform(rng, 1.0, 150.0);
  const double scale = std::cbrt(z.mass);
  const double r = std::clamp(0.03 * scale * uniform(rng, 0.6, 1.6), 0.03, 0.2);
  const double size = 0.12 * scale;  // 0.12 m at 1 kg, 0.64 m at 150 kg
  const double R = std::max(0.5 * size * uniform(rng, 0.8, 1.25), r + 0.02);
  static constexpr std::array<double, 3> kSupplies = {12.0, 24.0, 48.0};
  const int lo = z.mass < 5.0 ? 0 : 1, hi = z.mass > 50.0 ? 2 : (z.mass < 5.0 ? 1 : 2);
  const double u_max = kSupplies[static_cast<std::size_t>(std::uniform_int_distribution<int>(lo, hi)(rng))];
  z.free_speed = uniform(rng, 0.8, 2.5);
  z.stall_accel = log_uniform(rng, 2.0, 20.0);
  z.tau_e = log_uniform(rng, 0.2e-3, 5e-3);

  core::RobotProfile<double>& p = z.truth;
  core::RobotParams<double>& m = p.params;
  m.r = r;
  m.R = R;
  p.u_max = u_max;
  m.N = log_uniform(rng, 10.0, 100.0);
  m.mw = uniform(rng, 0.03, 0.08) * z.mass;
  m.mc = z.mass - 2.0 * m.mw;
  m.d = uniform(rng, 0.0, 0.3) * R;
  const double length = 2.0 * R * uniform(rng, 1.0, 1.5), width = 2.0 * R;
  m.Ic = m.mc * (length * length + width * width) / 12.0;
  m.Iw = 0.5 * m.mw * r * r * uniform(rng, 1.0, 3.0);  // the wheel and the rotor reflected through the gear
  m.Im = 0.25 * m.mw * r * r;
  const double nke = u_max * r / z.free_speed;  // N K_E: the back-EMF takes the supply at the free speed
  m.KE = nke / m.N;
  m.KT = m.KE;  // SI units
  const Eigen::Matrix2d M = core::inertia_matrix(m);
  const double i_stall = z.stall_accel / r * (M(0, 0) + M(0, 1)) / nke;
  m.Ra = u_max / i_stall;
  m.La = z.tau_e * m.Ra;
  m.d11 = m.d22 = uniform(rng, 0.01, 0.05) * nke * nke / m.Ra;
  static constexpr std::array<double, 4> kEncoders = {48.0, 256.0, 1024.0, 4096.0};
  p.counts_per_rev = kEncoders[static_cast<std::size_t>(std::uniform_int_distribution<int>(0, 3)(rng))] * m.N;
  p.current_limit = i_stall;
  p.right_sign = p.left_sign = 1.0;
  p.given = (1u << core::kProfileFields) - 1u;
  p.given &= ~((1u << unsigned(core::ProfileField::kVMax)) | (1u << unsigned(core::ProfileField::kOmegaMax)) |
               (1u << unsigned(core::ProfileField::kWheelSpeedMax)) |
               (1u << unsigned(core::ProfileField::kWheelAccelMax)));
  core::derive_limits(p);
  z.imperfections.coulomb = uniform(rng, 0.01, 0.04) * nke * i_stall;
  const double mismatch = uniform(rng, -0.03, 0.03);
  z.imperfections.motor_scale = Eigen::Vector2d(1.0 + mismatch, 1.0 - mismatch);
  return z;
}

double max_sigma(const RunSummary& m) {
  return std::max({m.tracking[0].std, m.tracking[1].std, m.tracking[2].std});
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

const char* to_string(ZooMode m) {
  switch (m) {
    case ZooMode::kExact:
      return "exact";
    case ZooMode::kGeometry:
      return "geometry";
    case ZooMode::kGeometryNoLearn:
      return "geometry_no_learning";
  }
  return "?";
}

const char* to_string(ZooScenario z) { return z == ZooScenario::kPaper ? "paper" : "fast"; }

ZooRobot draw_zoo_robot(std::uint64_t seed, unsigned index) {
  std::mt19937_64 rng(seed_mix(seed ^ seed_mix(index)));
  ZooRobot z = draw_once(rng, index);
  // A draw outside the profile's ranges (none seen in 2 x 200 robots) is drawn again from the same stream.
  for (int tries = 0; tries < 100 && core::first_invalid_field(z.truth) != core::ProfileField::kCount;
       ++tries)
    z = draw_once(rng, index);
  return z;
}

std::string ZooVerdict::reason() const {
  std::string s;
  const auto add = [&](bool b, const char* what) {
    if (!b) return;
    if (!s.empty()) s += '+';  // not ',': the reason is one field of the CSV
    s += what;
  };
  add(stopped, "stopped");
  add(non_finite, "non_finite");
  add(sigma, "sigma");
  add(mean, "mean");
  add(saturation, "saturation");
  add(smoothness, "du");
  add(goal, "goal");
  add(drive_off, "drive_off");
  return s;
}

ZooVerdict judge_zoo_run(const RunResult& r) {
  const RunSummary& m = r.summary;
  ZooVerdict v;
  v.stopped = r.outcome != RunOutcome::kCompleted;
  v.non_finite = !summary_finite(m) || m.invalid_ticks > 0;
  for (const AxisStats& a : m.tracking) {
    v.sigma = v.sigma || !(a.std <= 0.004);
    v.mean = v.mean || !(std::abs(a.mean) <= 0.001);
  }
  v.saturation = !(m.saturation_fraction < 0.01);
  v.smoothness = !(m.mean_abs_du <= 0.5);
  v.goal = !(m.goal_error < 0.02);
  v.drive_off = !v.stopped && !(m.goal_error <= 0.5);
  return v;
}

Scenario zoo_scenario(const Scenario& base, const ZooRobot& robot, ZooMode mode, ZooScenario z) {
  Scenario s = base;
  apply_plant_profile(s, robot.truth);
  s.plant.imperfections = robot.imperfections;
  if (mode == ZooMode::kExact) {
    apply_robot_profile(s, robot.truth);
  } else {
    const core::RobotParams<double>& t = robot.truth.params;
    core::RobotProfile<double> g = core::geometry_defaults(t.r, t.R, robot.truth.u_max);
    g.counts_per_rev = robot.truth.counts_per_rev;  // the encoder's data sheet
    g.mark(core::ProfileField::kCountsPerRev);
    core::derive_limits(g);
    apply_robot_profile(s, g);
    if (mode == ZooMode::kGeometryNoLearn) s.ionc.rhonn.learning = false;
  }
  if (z == ZooScenario::kFast) {
    // The paper's path at the robot's speed: per metre travelled, the planner's heading law (49)-(51) acts as
    // at 0.2 m/s, so its turn gains and turn-rate bound scale with the speed (its approach, (52), is already
    // per metre).
    const double speedup = 0.6 * robot.truth.limits.v_max / s.planner.v_nominal;
    s.planner.v_nominal *= speedup;
    s.planner.k_d *= speedup;
    s.planner.k_o *= speedup;
    s.planner.omega_max *= speedup;
  }
  return s;
}

std::vector<ZooRun> run_zoo(const ZooSpec& spec, const Scenario& base, unsigned threads,
                            const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<ZooRobot> robots;
  for (unsigned i = 0; i < spec.n; ++i) robots.push_back(draw_zoo_robot(spec.seed, i));
  std::vector<ZooRun> runs;
  for (unsigned i = 0; i < spec.n; ++i) {
    for (ZooScenario z : kScenarios) {
      for (ZooMode mode : kModes) {
        for (ControllerType c : all_controllers()) {
          if (mode == ZooMode::kGeometryNoLearn && c != ControllerType::kIonc) continue;
          ZooRun r;
          r.robot = i;
          r.mode = mode;
          r.scenario = z;
          r.controller = c;
          runs.push_back(r);
        }
      }
    }
  }
  std::mutex mu;
  std::size_t done = 0;
  parallel_jobs(runs.size(), threads, [&](std::size_t job) {
    ZooRun& r = runs[job];
    Scenario s = zoo_scenario(base, robots[r.robot], r.mode, r.scenario);
    s.controller = r.controller;
    try {
      validate_scenario(s);
      r.result = spec.bus ? run_virtual_bus(s) : run_closed_loop(s);
    } catch (const std::exception& e) {
      r.result = RunResult{};
      r.result.outcome = RunOutcome::kNeverEnabled;
      r.result.final_state = std::string("refused: ") + e.what();
      r.result.summary.goal_error = std::nan("");
    }
    r.verdict = judge_zoo_run(r.result);
    if (progress) {
      const std::lock_guard<std::mutex> lock(mu);
      progress(++done, runs.size());
    }
  });
  return runs;
}

namespace {

struct Group {
  ControllerType controller;
  ZooMode mode;
};

std::vector<Group> groups() {
  std::vector<Group> g;
  for (ZooMode mode : kModes)
    for (ControllerType c : all_controllers())
      if (mode != ZooMode::kGeometryNoLearn || c == ControllerType::kIonc) g.push_back({c, mode});
  return g;
}

/// Share of robots x scenarios, exact profile, where IONC's sigma is at most PI's on x, y and theta.
double ionc_beats_pi(const std::vector<ZooRun>& runs) {
  std::size_t n = 0, wins = 0;
  for (const ZooRun& a : runs) {
    if (a.mode != ZooMode::kExact || a.controller != ControllerType::kIonc) continue;
    for (const ZooRun& b : runs) {
      if (b.robot != a.robot || b.mode != a.mode || b.scenario != a.scenario ||
          b.controller != ControllerType::kPi)
        continue;
      ++n;
      bool win = true;
      for (unsigned k = 0; k < 3; ++k)
        win = win && a.result.summary.tracking[k].std <= b.result.summary.tracking[k].std;
      wins += win ? 1 : 0;
    }
  }
  return n == 0 ? 0.0 : static_cast<double>(wins) / static_cast<double>(n);
}

nlohmann::ordered_json group_json(const std::vector<ZooRun>& runs, const Group& g) {
  std::size_t n = 0, passed = 0, stopped = 0, diverged = 0, drive_off = 0, non_finite = 0;
  std::vector<double> sigma, saturation;
  nlohmann::ordered_json reasons = nlohmann::ordered_json::object();
  for (const ZooRun& r : runs) {
    if (r.controller != g.controller || r.mode != g.mode) continue;
    ++n;
    passed += r.verdict.passed() ? 1 : 0;
    stopped += r.verdict.stopped ? 1 : 0;
    diverged += (r.result.final_faults & protocol::kFaultDivergence) != 0 ? 1 : 0;
    drive_off += r.verdict.drive_off ? 1 : 0;
    non_finite += r.verdict.non_finite ? 1 : 0;
    if (!r.verdict.passed()) {
      const std::string why = r.verdict.reason();
      reasons[why] = reasons.value(why, 0) + 1;
    }
    if (summary_finite(r.result.summary)) {
      sigma.push_back(max_sigma(r.result.summary));
      saturation.push_back(r.result.summary.saturation_fraction);
    }
  }
  nlohmann::ordered_json j;
  j["controller"] = controller_name(g.controller);
  j["mode"] = to_string(g.mode);
  j["runs"] = n;
  j["passed"] = passed;
  j["pass_rate"] = n ? static_cast<double>(passed) / static_cast<double>(n) : 0.0;
  j["stopped"] = stopped;
  j["diverged"] = diverged;
  j["drive_offs"] = drive_off;
  j["non_finite"] = non_finite;
  j["sigma_max_median"] = sigma.empty() ? 0.0 : quantile(sigma, 0.5);
  j["sigma_max_p90"] = sigma.empty() ? 0.0 : quantile(sigma, 0.9);
  j["saturation_median"] = saturation.empty() ? 0.0 : quantile(saturation, 0.5);
  j["saturation_p90"] = saturation.empty() ? 0.0 : quantile(saturation, 0.9);
  j["failures"] = reasons;
  return j;
}

}  // namespace

nlohmann::ordered_json zoo_json(const ZooSpec& spec, const std::vector<ZooRobot>& robots,
                                const std::vector<ZooRun>& runs, double seconds) {
  nlohmann::ordered_json j;
  j["robots"] = spec.n;
  j["seed"] = spec.seed;
  j["bus"] = spec.bus ? "virtual" : "none";
  j["seconds"] = seconds;
  j["ionc_sigma_at_most_pi"] = ionc_beats_pi(runs);
  nlohmann::ordered_json summary = nlohmann::ordered_json::array();
  for (const Group& g : groups()) summary.push_back(group_json(runs, g));
  j["summary"] = summary;
  nlohmann::ordered_json rj = nlohmann::ordered_json::array();
  for (const ZooRobot& z : robots) {
    nlohmann::ordered_json o;
    o["index"] = z.index;
    for (std::size_t i = 0; i < core::kProfileFields; ++i) {
      const auto f = static_cast<core::ProfileField>(i);
      o[core::field_info(f).name] = core::profile_value(z.truth, f);
    }
    o["mass"] = z.mass;
    o["free_speed"] = z.free_speed;
    o["stall_accel"] = z.stall_accel;
    o["tau_e"] = z.tau_e;
    o["coulomb"] = z.imperfections.coulomb;
    o["motor_scale"] = {z.imperfections.motor_scale(0), z.imperfections.motor_scale(1)};
    rj.push_back(o);
  }
  j["robot_list"] = rj;
  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  for (const ZooRun& r : runs) {
    const RunSummary& m = r.result.summary;
    nlohmann::ordered_json o;
    o["robot"] = r.robot;
    o["scenario"] = to_string(r.scenario);
    o["mode"] = to_string(r.mode);
    o["controller"] = controller_name(r.controller);
    o["outcome"] = to_string(r.result.outcome);
    o["final_state"] = r.result.final_state;
    o["final_faults"] = r.result.final_faults;
    o["divergence_peak"] = r.result.divergence_peak;
    o["divergence_onset"] = r.result.divergence_onset;
    o["events"] = events_json(r.result);
    o["passed"] = r.verdict.passed();
    o["why"] = r.verdict.reason();
    const auto num = [](double v) {
      return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
    };
    o["sigma"] = {num(m.tracking[0].std), num(m.tracking[1].std), num(m.tracking[2].std)};
    o["mean"] = {num(m.tracking[0].mean), num(m.tracking[1].mean), num(m.tracking[2].mean)};
    o["saturation_fraction"] = num(m.saturation_fraction);
    o["mean_abs_du"] = num(m.mean_abs_du);
    o["goal_error"] = num(m.goal_error);
    all.push_back(o);
  }
  j["runs"] = all;
  return j;
}

void write_zoo_csv(std::ostream& out, const std::vector<ZooRobot>& robots, const std::vector<ZooRun>& runs) {
  out << "robot,mass,r,R,u_max,tau_e,free_speed,stall_accel,scenario,mode,controller,outcome,final_faults,"
         "passed,why,sigma_x,sigma_y,sigma_theta,mean_x,mean_y,mean_theta,saturation,mean_abs_du,goal_"
         "error,divergence_peak\n";
  for (const ZooRun& r : runs) {
    const ZooRobot& z = robots[r.robot];
    const RunSummary& m = r.result.summary;
    out << r.robot << ',' << fmt(z.mass) << ',' << fmt(z.truth.params.r) << ',' << fmt(z.truth.params.R)
        << ',' << fmt(z.truth.u_max) << ',' << fmt(z.tau_e) << ',' << fmt(z.free_speed) << ','
        << fmt(z.stall_accel) << ',' << to_string(r.scenario) << ',' << to_string(r.mode) << ','
        << controller_name(r.controller) << ',' << to_string(r.result.outcome) << ',' << r.result.final_faults
        << ',' << (r.verdict.passed() ? 1 : 0) << ',' << r.verdict.reason();
    for (unsigned k = 0; k < 3; ++k) out << ',' << fmt(m.tracking[k].std);
    for (unsigned k = 0; k < 3; ++k) out << ',' << fmt(m.tracking[k].mean);
    out << ',' << fmt(m.saturation_fraction) << ',' << fmt(m.mean_abs_du) << ',' << fmt(m.goal_error) << ','
        << fmt(r.result.divergence_peak) << '\n';
  }
}

void print_zoo_table(std::ostream& out, const ZooSpec& spec, const std::vector<ZooRun>& runs,
                     double seconds) {
  char line[256];
  std::snprintf(line, sizeof line, "zoo: %u robots, seed %llu, 2 scenarios, %s, %zu runs in %.1f s\n", spec.n,
                static_cast<unsigned long long>(spec.seed), spec.bus ? "virtual bus" : "in process",
                runs.size(), seconds);
  out << line;
  out << "bars: sigma x, y, theta <= 0.004, |mean| <= 0.001, saturated < 1 %, mean |du| <= 0.5 V, goal < 2 "
         "cm\n";
  std::snprintf(line, sizeof line, "%-10s %-22s %9s %8s %8s %9s %9s %12s %12s %9s\n", "controller", "mode",
                "passed", "rate", "faults", "diverged", "drive-off", "sigma med", "sigma p90", "sat med");
  out << line;
  for (const Group& g : groups()) {
    const nlohmann::ordered_json j = group_json(runs, g);
    std::snprintf(line, sizeof line, "%-10s %-22s %4zu/%-4zu %7.1f%% %8zu %9zu %9zu %12.3g %12.3g %8.2f%%\n",
                  controller_name(g.controller), to_string(g.mode), j["passed"].get<std::size_t>(),
                  j["runs"].get<std::size_t>(), 100.0 * j["pass_rate"].get<double>(),
                  j["stopped"].get<std::size_t>(), j["diverged"].get<std::size_t>(),
                  j["drive_offs"].get<std::size_t>(), j["sigma_max_median"].get<double>(),
                  j["sigma_max_p90"].get<double>(), 100.0 * j["saturation_median"].get<double>());
    out << line;
  }
  std::snprintf(line, sizeof line,
                "IONC sigma <= PI sigma on x, y and theta (exact profile): %.1f %% of runs\n",
                100.0 * ionc_beats_pi(runs));
  out << line;
}

int run_zoo_command(const Scenario& base, const ZooSpec& spec, unsigned threads, const std::string& csv_path,
                    const std::string& json_path) {
  std::ofstream csv = open_output_file(csv_path), json = open_output_file(json_path);
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t last_percent = 101;
  const auto runs = run_zoo(spec, base, threads, [&](std::size_t done, std::size_t total) {
    const std::size_t percent = 100 * done / total;
    if (percent == last_percent && done != total) return;
    last_percent = percent;
    std::fprintf(stderr, "\rzoo: %zu/%zu runs", done, total);
    if (done == total) std::fprintf(stderr, "\n");
  });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<ZooRobot> robots;
  for (unsigned i = 0; i < spec.n; ++i) robots.push_back(draw_zoo_robot(spec.seed, i));
  print_zoo_table(std::cout, spec, runs, seconds);
  if (csv) write_zoo_csv(csv, robots, runs);
  if (json) json << zoo_json(spec, robots, runs, seconds).dump(1) << '\n';
  return 0;
}

}  // namespace diffbot::sim
