#include "runner/report.hpp"

#include <cstdio>

#include "scenario/scenario_keys.hpp"

namespace diffbot::sim {
namespace {

const char* scalar_name(Scalar s) { return s == Scalar::kFloat ? "float" : "double"; }

}  // namespace

CsvWriter::CsvWriter(std::ostream& out) : out_(out) {
  out_ << "t,x,y,theta,nu1,nu2,i1,i2,x_ref,y_ref,theta_ref,v_ref,omega_ref,nu1_des,nu2_des,i1_des,i2_des,u1,"
          "u2,saturated,e1,e2,e3,e4,e5,e6,e7,clf_margin,tau_d1,tau_d2,x_meas,y_meas,theta_meas,v_cmd,"
          "omega_cmd,vision_frame,vision_estimate\n";
}

void CsvWriter::operator()(const TickRecord& r) {
  char buf[64];
  auto put = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.10g", v);
    out_ << buf;
  };
  put(r.t);
  for (int i = 0; i < 7; ++i) out_ << ',', put(r.plant(i));
  for (int i = 0; i < 3; ++i) out_ << ',', put(r.reference(i));
  out_ << ',', put(r.v_ref);
  out_ << ',', put(r.omega_ref);
  for (int i = 0; i < 2; ++i) out_ << ',', put(r.wheel_desired(i));
  for (int i = 0; i < 2; ++i) out_ << ',', put(r.current_desired(i));
  for (int i = 0; i < 2; ++i) out_ << ',', put(r.u(i));
  out_ << ',' << (r.saturated ? 1 : 0);
  for (double e : r.identification_error) out_ << ',', put(e);
  out_ << ',', put(r.clf_valid ? r.clf_margin : 0.0);
  for (int i = 0; i < 2; ++i) out_ << ',', put(r.tau_d(i));
  for (int i = 0; i < 3; ++i) out_ << ',', put(r.measured_pose(i));
  out_ << ',', put(r.v_cmd);
  out_ << ',', put(r.omega_cmd);
  out_ << ',' << (r.vision_frame ? 1 : 0) << ',' << (r.vision_estimate ? 1 : 0);
  out_ << '\n';
}

nlohmann::ordered_json summary_json(const Scenario& s, const std::string& controller, const RunResult& r) {
  const RunSummary& m = r.summary;
  nlohmann::ordered_json j;
  j["controller"] = controller;
  j["scenario"] = s.name;
  j["scalar"] = scalar_name(s.scalar);
  j["seed"] = s.seed;
  const char* axes[3] = {"x", "y", "theta"};
  for (unsigned a = 0; a < 3; ++a) {
    j["tracking_error"][axes[a]] = {
        {"mean", m.tracking[a].mean}, {"std", m.tracking[a].std}, {"rmse", m.tracking[a].rmse}};
  }
  j["saturation_fraction"] = m.saturation_fraction;
  j["mean_abs_du"] = m.mean_abs_du;
  j["identification_rms"] = m.identification_rms;
  j["clf_violations"] = m.clf_violations;
  j["final_pose"] = {m.final_pose(0), m.final_pose(1), m.final_pose(2)};
  j["goal_error"] = m.goal_error;
  j["ticks"] = m.ticks;
  j["covariance_resets"] = m.covariance_resets;
  j["feedback_age_us"] = {
      {"min", m.feedback_age_min_us}, {"median", m.feedback_age_median_us}, {"max", m.feedback_age_max_us}};
  j["late_ticks"] = m.late_ticks;
  j["unmeasured_ticks"] = m.unmeasured_ticks;
  j["outcome"] = to_string(r.outcome);
  j["final_state"] = r.final_state;
  j["final_faults"] = r.final_faults;
  j["divergence_peak"] = r.divergence_peak;
  j["divergence_onset"] = r.divergence_onset;
  j["events"] = events_json(r);
  if (r.vision_bridged_frames) j["vision"]["bridged_frames"] = *r.vision_bridged_frames;
  if (r.bus) j["bus"] = bus_json(*r.bus);
  return j;
}

nlohmann::ordered_json events_json(const RunResult& r) {
  nlohmann::ordered_json events = nlohmann::ordered_json::array();
  for (const auto& [t, e] : r.events) events.push_back({{"t", t}, {"state", e}});
  return events;
}

nlohmann::ordered_json bus_json(const BusReport& b) {
  nlohmann::ordered_json j;
  j["frames"] = b.frames;
  j["bits"] = b.bits;
  j["load_500k"] = b.load_500k;
  j["lost"] = b.lost;
  j["corrupted"] = b.corrupted;
  j["duplicated"] = b.duplicated;
  j["reordered"] = b.reordered;
  for (const NodeCounters& n : b.nodes) {
    for (const auto& [k, v] : n.counters) j["nodes"][n.name][k] = v;
  }
  j["load_1m"] = b.load_1m;
  if (b.vesc) {
    for (const auto& [k, v] : *b.vesc) j["vesc"][k] = v;
  }
  return j;
}

void print_summary(std::ostream& out, const Scenario& s, const std::string& controller, const RunResult& r) {
  const RunSummary& m = r.summary;
  char line[256];
  std::snprintf(line, sizeof line, "scenario %s: %s (%s), %u ticks of T = %g s, seed %llu\n", s.name.c_str(),
                controller.c_str(), scalar_name(s.scalar), m.ticks, s.T,
                static_cast<unsigned long long>(s.seed));
  out << line;
  out << "tracking error (plant - reference), every tick:\n";
  out << "  axis          mean         std        rmse\n";
  const char* axes[3] = {"x [m]", "y [m]", "theta [rad]"};
  for (unsigned a = 0; a < 3; ++a) {
    std::snprintf(line, sizeof line, "  %-11s %+.6f  %.6f  %.6f\n", axes[a], m.tracking[a].mean,
                  m.tracking[a].std, m.tracking[a].rmse);
    out << line;
  }
  std::snprintf(
      line, sizeof line,
      "smoothness: voltage saturated on %.2f %% of ticks after 0.5 s, mean |u_k - u_k-1| = %.4f V\n",
      100.0 * m.saturation_fraction, m.mean_abs_du);
  out << line;
  out << "identification RMS per neuron (x, y, theta, nu1, nu2, i1, i2):";
  for (double v : m.identification_rms) {
    std::snprintf(line, sizeof line, " %.2e", v);
    out << line;
  }
  out << '\n';
  std::snprintf(line, sizeof line, "CLF condition violated on %u ticks; EKF covariance resets: %u\n",
                m.clf_violations, m.covariance_resets);
  out << line;
  std::snprintf(line, sizeof line, "final pose [%.4f, %.4f, %.4f], goal error %.4f m\n", m.final_pose(0),
                m.final_pose(1), m.final_pose(2), m.goal_error);
  out << line;
  if (r.outcome != RunOutcome::kCompleted) {
    std::snprintf(line, sizeof line, "outcome: %s (the controller %s; final state %s, faults 0x%04X)\n",
                  to_string(r.outcome),
                  r.outcome == RunOutcome::kNeverEnabled ? "was never enabled" : "did not run to the end",
                  r.final_state.c_str(), static_cast<unsigned>(r.final_faults));
    out << line;
  }
  if (!r.bus) return;
  const BusReport& b = *r.bus;
  std::snprintf(
      line, sizeof line,
      "virtual bus: %llu frames, load %.1f %% at 500 kbit/s; injected: %llu lost, %llu corrupted, %llu "
      "duplicated, %llu reordered\n",
      static_cast<unsigned long long>(b.frames), 100.0 * b.load_500k, static_cast<unsigned long long>(b.lost),
      static_cast<unsigned long long>(b.corrupted), static_cast<unsigned long long>(b.duplicated),
      static_cast<unsigned long long>(b.reordered));
  out << line;
  for (const NodeCounters& n : b.nodes) {
    out << "  " << n.name << ':';
    for (const auto& [k, v] : n.counters) {
      if (v != 0) out << ' ' << k << '=' << v;
    }
    out << '\n';
  }
  if (b.vesc) {
    out << "  vesc link:";
    for (const auto& [k, v] : *b.vesc) out << ' ' << k << '=' << v;
    out << '\n';
  }
  out << "  controller states:";
  for (const auto& [t, e] : r.events) {
    std::snprintf(line, sizeof line, " %.2f s %s,", t, e.c_str());
    out << line;
  }
  out << '\n';
}

std::ofstream open_output_file(const std::string& path) {
  std::ofstream f;
  if (path.empty()) return f;
  f.open(path);
  if (!f) throw ScenarioError("cannot write '" + path + "'");
  return f;
}

}  // namespace diffbot::sim
