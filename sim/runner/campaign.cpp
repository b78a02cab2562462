#include "runner/campaign.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>

#include "diffbot/config/yaml_file.hpp"
#include "runner/report.hpp"
#include "runner/run.hpp"
#include "runner/run_stats.hpp"
#include "runner/table1.hpp"
#include "scenario/scenario_keys.hpp"

namespace diffbot::sim {
namespace {

std::uint64_t mix(std::uint64_t x) { return seed_mix(x); }

std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

Draw parse_draw(const YAML::Node& node, const std::string& where) {
  if (!node.IsMap() || node.size() != 1)
    throw ScenarioError(where + ": expected {uniform: [low, high]} or {normal: [mean, std]}");
  const std::string kind = node.begin()->first.as<std::string>();
  const YAML::Node args = node.begin()->second;
  if (!args.IsSequence() || args.size() != 2)
    throw ScenarioError(where + ": '" + kind + "' needs a list of two numbers");
  Draw d;
  try {
    d.a = args[0].as<double>();
    d.b = args[1].as<double>();
  } catch (const YAML::Exception&) {
    throw ScenarioError(where + ": '" + kind + "' needs a list of two numbers");
  }
  if (!std::isfinite(d.a) || !std::isfinite(d.b)) throw ScenarioError(where + ": values must be finite");
  if (kind == "uniform") {
    d.kind = Draw::Kind::kUniform;
    if (d.b < d.a) throw ScenarioError(where + ": uniform needs low <= high");
  } else if (kind == "normal") {
    d.kind = Draw::Kind::kNormal;
    if (d.b < 0) throw ScenarioError(where + ": normal needs std >= 0");
  } else {
    throw ScenarioError(where + ": unknown distribution '" + kind + "' (uniform|normal)");
  }
  return d;
}

/// Number of components of a scenario key's value ("[a, b]" has two).
unsigned key_components(const Scenario& base, const std::string& key) {
  for (const auto& [k, v] : scenario_keys(base)) {
    if (k != key) continue;
    if (v.empty() || v.front() != '[') return 1;
    return static_cast<unsigned>(std::count(v.begin(), v.end(), ',') + 1);
  }
  throw ScenarioError("unknown scenario key '" + key + "' (diffbot-sim --list-keys shows them all)");
}

void flatten_overrides(const YAML::Node& node, const std::string& prefix, std::vector<std::string>& out,
                       const std::string& path) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string k = kv.first.as<std::string>();
      flatten_overrides(kv.second, prefix.empty() ? k : prefix + "." + k, out, path);
    }
  } else if (node.IsSequence()) {
    std::string joined;
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (i) joined += ',';
      joined += node[i].as<std::string>();
    }
    out.push_back(prefix + "=" + joined);
  } else if (node.IsScalar()) {
    out.push_back(prefix + "=" + node.as<std::string>());
  } else {
    throw ScenarioError(path + ": key '" + prefix + "' has no value");
  }
}

/// A number of the summary JSON; NaN where it is null (no finite run).
double number(const nlohmann::ordered_json& v) { return v.is_number() ? v.get<double>() : std::nan(""); }

}  // namespace

bool summary_finite(const RunSummary& m) {
  for (const AxisStats& a : m.tracking) {
    if (!std::isfinite(a.mean) || !std::isfinite(a.std) || !std::isfinite(a.rmse)) return false;
  }
  return std::isfinite(m.saturation_fraction) && std::isfinite(m.mean_abs_du) &&
         std::isfinite(m.goal_error) && m.final_pose.allFinite();
}

std::uint64_t seed_mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double Draw::sample(std::mt19937_64& rng) const {
  if (kind == Kind::kUniform) return a == b ? a : std::uniform_real_distribution<double>(a, b)(rng);
  if (b == 0.0) return a;
  std::normal_distribution<double> n(a, b);
  for (;;) {
    const double v = n(rng);
    if (std::abs(v - a) <= 3.0 * b) return v;
  }
}

namespace {

/// The campaign file's `campaign:` section: runs, seed, bus, controllers and the failure thresholds.
void parse_campaign_section(const YAML::Node& node, const std::string& path, CampaignSpec& spec) {
  for (const auto& e : node) {
    const std::string k = e.first.as<std::string>();
    const YAML::Node& v = e.second;
    if (k == "n") {
      const long long n = v.as<long long>();
      if (n < 1 || n > 1000000) throw ScenarioError(path + ": campaign.n must be in 1..1000000");
      spec.n = static_cast<unsigned>(n);
    } else if (k == "seed") {
      spec.seed = v.as<std::uint64_t>();
    } else if (k == "bus") {
      const std::string b = v.as<std::string>();
      if (b != "virtual" && b != "none") throw ScenarioError(path + ": campaign.bus must be virtual|none");
      spec.bus = b == "virtual";
    } else if (k == "controllers") {
      spec.controllers.clear();
      for (const auto& c : v) {
        const auto t = controller_from_name(c.as<std::string>());
        if (!t) throw ScenarioError(path + ": unknown controller '" + c.as<std::string>() + "'");
        spec.controllers.push_back(*t);
      }
      if (spec.controllers.empty()) throw ScenarioError(path + ": campaign.controllers is empty");
    } else if (k == "failure") {
      for (const auto& f : v) {
        const std::string fk = f.first.as<std::string>();
        if (fk == "goal_error") {
          spec.failure.goal_error = f.second.as<double>();
        } else if (fk == "saturation") {
          spec.failure.saturation = f.second.as<double>();
        } else {
          throw ScenarioError(path + ": unknown key 'campaign.failure." + fk + "'");
        }
      }
    } else {
      throw ScenarioError(path + ": unknown key 'campaign." + k + "'");
    }
  }
}

/// The `draws:` section: a distribution per scenario key, each key resolved against the base scenario.
void parse_draws_section(const YAML::Node& node, const std::string& path, const Scenario& base,
                         CampaignSpec& spec) {
  if (!node.IsMap()) throw ScenarioError(path + ": 'draws' must map scenario keys to distributions");
  for (const auto& e : node) {
    DrawnKey d;
    d.key = e.first.as<std::string>();
    d.draw = parse_draw(e.second, path + ": draws." + d.key);
    try {
      d.components = key_components(base, d.key);
    } catch (const ScenarioError& err) {
      throw ScenarioError(path + ": draws: " + err.what());
    }
    spec.draws.push_back(d);
  }
}

}  // namespace

CampaignSpec load_campaign_file(const std::string& path, const Scenario& base) {
  YAML::Node root;
  try {
    root = config::load_yaml_file(path, "campaign file");
  } catch (const config::YamlFileError& e) {
    throw ScenarioError(e.what());
  }
  if (!root.IsMap()) throw ScenarioError("campaign file '" + path + "': top level must be a map");
  CampaignSpec spec;
  try {
    for (const auto& kv : root) {
      const std::string section = kv.first.as<std::string>();
      if (section == "campaign") {
        parse_campaign_section(kv.second, path, spec);
      } else if (section == "scenario") {
        flatten_overrides(kv.second, "", spec.overrides, path);
      } else if (section == "draws") {
        parse_draws_section(kv.second, path, base, spec);
      } else {
        throw ScenarioError(path + ": unknown section '" + section + "' (campaign|scenario|draws)");
      }
    }
  } catch (const YAML::Exception& e) {
    throw ScenarioError("campaign file '" + path + "': " + e.what());
  }
  // Every override and draw must reach a real key with a valid value: try them once on the base.
  try {
    const Scenario s = campaign_scenario(spec, base, 0);
    if (!(s.duration > 0.0) || !(s.T > 0.0)) throw ScenarioError("duration and T must be > 0");
  } catch (const ScenarioError& e) {
    throw ScenarioError(path + ": " + e.what());
  }
  return spec;
}

std::string RunVerdict::reason() const {
  std::string r;
  auto add = [&r](const char* w) {
    if (!r.empty()) r += '+';
    r += w;
  };
  if (non_finite) add("nan");
  if (goal) add("goal");
  if (saturation) add("saturation");
  if (stopped) add("stopped");
  return r.empty() ? "ok" : r;
}

RunVerdict classify_run(const RunResult& r, const FailureCriteria& c) {
  const RunSummary& m = r.summary;
  RunVerdict v;
  v.non_finite = !summary_finite(m) || m.invalid_ticks > 0;
  v.goal = !(m.goal_error <= c.goal_error);
  v.saturation = !(m.saturation_fraction <= c.saturation);
  v.stopped = r.outcome != RunOutcome::kCompleted;
  return v;
}

Scenario campaign_scenario(const CampaignSpec& spec, const Scenario& base, unsigned index,
                           std::vector<double>* drawn) {
  Scenario s = base;
  for (const auto& o : spec.overrides) apply_override(s, o);
  std::mt19937_64 rng(mix(spec.seed ^ mix(index)));
  s.seed = rng() >> 11;  // below 2^53, so the seed key round-trips
  if (drawn) drawn->clear();
  for (const DrawnKey& d : spec.draws) {
    std::string value;
    for (unsigned c = 0; c < d.components; ++c) {
      const double v = d.draw.sample(rng);
      if (drawn) drawn->push_back(v);
      if (c) value += ',';
      value += fmt(v);
    }
    set_scenario_key(s, d.key, value);
  }
  return s;
}

std::vector<CampaignRun> run_campaign(
    const CampaignSpec& spec, const Scenario& base, unsigned threads,
    const std::function<void(std::size_t, std::size_t, std::size_t)>& progress) {
  const std::size_t n_ctrl = spec.controllers.size();
  std::vector<CampaignRun> runs(static_cast<std::size_t>(spec.n) * n_ctrl);
  std::mutex mutex;
  std::size_t done = 0, failures = 0;
  parallel_jobs(runs.size(), threads, [&](std::size_t job) {
    CampaignRun& r = runs[job];
    r.index = static_cast<unsigned>(job / n_ctrl);
    r.controller = spec.controllers[job % n_ctrl];
    Scenario s = campaign_scenario(spec, base, r.index, &r.drawn);
    s.controller = r.controller;
    r.seed = s.seed;
    const RunResult result = spec.bus ? run_virtual_bus(s) : run_closed_loop(s);
    r.summary = result.summary;
    r.verdict = classify_run(result, spec.failure);
    if (progress) {
      const std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (r.verdict.failed()) ++failures;
      progress(done, runs.size(), failures);
    }
  });
  return runs;
}

const std::vector<std::string>& campaign_figures() {
  static const std::vector<std::string> f = {"mean_x",
                                             "std_x",
                                             "rmse_x",
                                             "mean_y",
                                             "std_y",
                                             "rmse_y",
                                             "mean_theta",
                                             "std_theta",
                                             "rmse_theta",
                                             "seen_std_x",
                                             "seen_std_y",
                                             "seen_std_theta",
                                             "saturation_fraction",
                                             "mean_abs_du",
                                             "goal_error"};
  return f;
}

double campaign_figure(const CampaignRun& r, std::size_t figure) {
  const RunSummary& m = r.summary;
  if (figure < 9) {
    const AxisStats& a = m.tracking[figure / 3];
    return figure % 3 == 0 ? a.mean : (figure % 3 == 1 ? a.std : a.rmse);
  }
  if (figure < 12) return r.summary.seen[figure - 9].std;
  if (figure == 12) return m.saturation_fraction;
  if (figure == 13) return m.mean_abs_du;
  return m.goal_error;
}

double quantile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

void write_campaign_csv(std::ostream& out, const CampaignSpec& spec, const std::vector<CampaignRun>& runs) {
  out << "run,controller,seed";
  for (const DrawnKey& d : spec.draws) {
    if (d.components == 1) {
      out << ',' << d.key;
    } else {
      for (unsigned c = 0; c < d.components; ++c) out << ',' << d.key << '[' << c << ']';
    }
  }
  for (const auto& f : campaign_figures()) out << ',' << f;
  out << ",failed,reason\n";
  for (const CampaignRun& r : runs) {
    out << r.index << ',' << controller_name(r.controller) << ',' << r.seed;
    for (double v : r.drawn) out << ',' << fmt(v);
    for (std::size_t f = 0; f < campaign_figures().size(); ++f) out << ',' << fmt(campaign_figure(r, f));
    out << ',' << (r.verdict.failed() ? 1 : 0) << ',' << r.verdict.reason() << '\n';
  }
}

nlohmann::ordered_json campaign_json(const CampaignSpec& spec, const std::vector<CampaignRun>& runs,
                                     double seconds) {
  nlohmann::ordered_json j;
  j["campaign"] = {
      {"n", spec.n},
      {"seed", spec.seed},
      {"bus", spec.bus ? "virtual" : "none"},
      {"failure", {{"goal_error", spec.failure.goal_error}, {"saturation", spec.failure.saturation}}},
      {"seconds", seconds}};
  for (const DrawnKey& d : spec.draws) {
    j["campaign"]["draws"][d.key][d.draw.kind == Draw::Kind::kUniform ? "uniform" : "normal"] = {d.draw.a,
                                                                                                 d.draw.b};
  }
  for (ControllerType c : spec.controllers) {
    nlohmann::ordered_json cj;
    unsigned n = 0, failed = 0, nan = 0, goal = 0, sat = 0, stopped = 0;
    std::vector<unsigned> failed_runs;
    std::vector<std::vector<double>> values(campaign_figures().size());
    for (const CampaignRun& r : runs) {
      if (r.controller != c) continue;
      ++n;
      if (r.verdict.failed()) {
        ++failed;
        failed_runs.push_back(r.index);
      }
      nan += r.verdict.non_finite;
      goal += r.verdict.goal;
      sat += r.verdict.saturation;
      stopped += r.verdict.stopped;
      if (r.verdict.non_finite) continue;  // quantiles of the finite runs; the NaN ones are counted
      for (std::size_t f = 0; f < values.size(); ++f) values[f].push_back(campaign_figure(r, f));
    }
    cj["runs"] = n;
    cj["failures"] = failed;
    cj["failures_by_cause"] = {{"nan", nan}, {"goal", goal}, {"saturation", sat}, {"stopped", stopped}};
    cj["failed_runs"] = failed_runs;
    for (std::size_t f = 0; f < values.size(); ++f) {
      cj["figures"][campaign_figures()[f]] = {{"median", quantile(values[f], 0.5)},
                                              {"p95", quantile(values[f], 0.95)}};
    }
    j["controllers"][controller_name(c)] = cj;
  }
  return j;
}

void print_campaign_summary(std::ostream& out, const CampaignSpec& spec, const std::vector<CampaignRun>& runs,
                            double seconds) {
  const nlohmann::ordered_json j = campaign_json(spec, runs, seconds);
  char line[320];
  std::snprintf(line, sizeof line, "campaign: %u runs per controller, seed %llu, %s, %.1f s\n", spec.n,
                static_cast<unsigned long long>(spec.seed), spec.bus ? "virtual bus" : "in-process", seconds);
  out << line;
  out << "  (std_*: true pose - reference; seen_*: the controller's measured pose - reference)\n";
  out << "  median / p95      std_x      std_y  std_theta seen_std_x seen_std_y seen_std_th      sat %"
         "     du V   goal m  failures (nan goal sat stopped)\n";
  for (ControllerType c : spec.controllers) {
    const auto& cj = j["controllers"][controller_name(c)];
    const char* keys[] = {"std_x", "std_y", "std_theta", "seen_std_x", "seen_std_y", "seen_std_theta"};
    for (const char* q : {"median", "p95"}) {
      std::snprintf(line, sizeof line, "  %-5s %-6s", q[0] == 'm' ? controller_name(c) : "", q);
      out << line;
      for (const char* k : keys) {
        std::snprintf(line, sizeof line, " %10.2e", number(cj["figures"][k][q]));
        out << line;
      }
      std::snprintf(line, sizeof line, " %10.3f %8.3f %8.4f",
                    100.0 * number(cj["figures"]["saturation_fraction"][q]),
                    number(cj["figures"]["mean_abs_du"][q]), number(cj["figures"]["goal_error"][q]));
      out << line;
      if (q[0] == 'm') {
        const auto& fc = cj["failures_by_cause"];
        std::snprintf(line, sizeof line, "  %u (%u %u %u %u)", cj["failures"].get<unsigned>(),
                      fc["nan"].get<unsigned>(), fc["goal"].get<unsigned>(), fc["saturation"].get<unsigned>(),
                      fc["stopped"].get<unsigned>());
        out << line;
      }
      out << '\n';
    }
  }
}

int run_campaign_command(const Scenario& base, const std::string& path, unsigned runs_override,
                         std::optional<std::uint64_t> seed_override, unsigned threads,
                         const std::string& csv_path, const std::string& json_path) {
  CampaignSpec spec = load_campaign_file(path, base);
  if (runs_override > 0) spec.n = runs_override;
  if (seed_override) spec.seed = *seed_override;
  std::ofstream csv = open_output_file(csv_path), json = open_output_file(json_path);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const auto runs =
      run_campaign(spec, base, threads, [&](std::size_t done, std::size_t total, std::size_t failed) {
        std::fprintf(stderr, "\rcampaign: %zu/%zu runs, %zu failed, %.1f s", done, total, failed, elapsed());
        if (done == total) std::fprintf(stderr, "\n");
      });
  const double seconds = elapsed();
  if (csv.is_open()) write_campaign_csv(csv, spec, runs);
  if (json.is_open()) json << campaign_json(spec, runs, seconds).dump(2) << '\n';
  print_campaign_summary(std::cout, spec, runs, seconds);
  return 0;
}

}  // namespace diffbot::sim
