// The emulated Cortex-M4F run (sim/emulated_mcu: the firmware task with the float32 controller and the
// software plant as its drives) against the double host build of the same scenario: diffbot-sim's
// in-process run with the truth-fed planner, no noise, tau_d = 0, 3000 ticks. The emulated output is
// produced by the ctest fixture mcu.emulated_run (run_emulated.cmake).
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "runner/run.hpp"

namespace {

struct Emulated {
  std::map<std::string, double> figures;
  std::map<std::string, std::uint64_t> counts;
  bool ended_ok = false;
  std::string error;
};

// Lines "DIFFBOT figure <name> <decimal> <0x bits>", "DIFFBOT count <name> <n>", "DIFFBOT end ok".
Emulated read_emulated(const std::string& path) {
  Emulated e;
  std::ifstream in(path);
  if (!in) {
    e.error = "cannot open '" + path + "' (did the fixture mcu.emulated_run run?)";
    return e;
  }
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string tag, kind, name;
    if (!(words >> tag >> kind) || tag != "DIFFBOT") continue;
    if (kind == "figure") {
      std::string decimal, bits;
      if (words >> name >> decimal >> bits && bits.rfind("0x", 0) == 0) {
        e.figures[name] =
            std::bit_cast<double>(static_cast<std::uint64_t>(std::stoull(bits.substr(2), nullptr, 16)));
      }
    } else if (kind == "count") {
      std::uint64_t n = 0;
      if (words >> name >> n) e.counts[name] = n;
    } else if (kind == "end") {
      words >> name;
      e.ended_ok = name == "ok";
    }
  }
  return e;
}

// The host reference: the emulated image's scenario through the same loop, the controller in double.
std::map<std::string, double> host_double_run() {
  diffbot::sim::Scenario s;
  s.references = diffbot::sim::ReferenceMode::kTruth;
  s.scalar = diffbot::sim::Scalar::kDouble;
  const diffbot::sim::RunSummary m = diffbot::sim::run_closed_loop(s).summary;
  std::map<std::string, double> f;
  const char* axes[3] = {"x", "y", "theta"};
  for (unsigned a = 0; a < 3; ++a) {
    f[std::string(axes[a]) + "_mean"] = m.tracking[a].mean;
    f[std::string(axes[a]) + "_std"] = m.tracking[a].std;
    f[std::string(axes[a]) + "_rmse"] = m.tracking[a].rmse;
  }
  f["saturation_fraction"] = m.saturation_fraction;
  f["mean_abs_du"] = m.mean_abs_du;
  f["goal_error"] = m.goal_error;
  for (unsigned i = 0; i < 7; ++i) f["id_rms_" + std::to_string(i + 1)] = m.identification_rms[i];
  return f;
}

// The pass criterion: within 5 % relative, or within 0.0005 absolute where the host figure is below 0.01.
bool within_tolerance(double emulated, double host) {
  const double diff = std::abs(emulated - host);
  if (std::abs(host) < 0.01) return diff <= 0.0005;
  return diff <= 0.05 * std::abs(host);
}

class EmulatedCortexM4f : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    emulated_ = new Emulated(read_emulated(DIFFBOT_EMULATED_OUTPUT));
    host_ = new std::map<std::string, double>(host_double_run());
  }
  static void TearDownTestSuite() {
    delete emulated_;
    delete host_;
  }
  static double emulated(const std::string& name) {
    const auto it = emulated_->figures.find(name);
    return it == emulated_->figures.end() ? std::nan("") : it->second;
  }
  static Emulated* emulated_;
  static std::map<std::string, double>* host_;
};

Emulated* EmulatedCortexM4f::emulated_ = nullptr;
std::map<std::string, double>* EmulatedCortexM4f::host_ = nullptr;

TEST_F(EmulatedCortexM4f, RunCompletedAllTicksWithValidControl) {
  ASSERT_TRUE(emulated_->error.empty()) << emulated_->error;
  EXPECT_TRUE(emulated_->ended_ok) << "no 'DIFFBOT end ok' line in " << DIFFBOT_EMULATED_OUTPUT;
  EXPECT_EQ(emulated_->counts["ticks"], 3000u);
  EXPECT_EQ(emulated_->counts["invalid_ticks"], 0u);
  EXPECT_EQ(emulated_->counts["running"], 1u) << "the task was still tracking at the end";
}

TEST_F(EmulatedCortexM4f, Table1FiguresMatchTheDoubleHostBuild) {
  ASSERT_TRUE(emulated_->error.empty()) << emulated_->error;
  ASSERT_FALSE(host_->empty());
  const char* table1[] = {"x_mean", "x_std",      "x_rmse",    "y_mean",    "y_std",
                          "y_rmse", "theta_mean", "theta_std", "theta_rmse"};
  std::cout << std::left << std::setw(22) << "figure" << std::setw(16) << "host double" << std::setw(16)
            << "emulated float"
            << "relative difference\n";
  for (const char* name : table1) {
    const double h = host_->at(name);
    const double e = emulated(name);
    std::cout << std::setw(22) << name << std::setw(16) << std::setprecision(6) << h << std::setw(16) << e
              << (h != 0.0 ? std::abs(e - h) / std::abs(h) : 0.0) << "\n";
    EXPECT_TRUE(within_tolerance(e, h)) << name << ": emulated " << e << " vs host " << h;
  }
}

// Every Table-1 figure is below 0.01 here, so the absolute floor alone would pass almost anything: the spread
// figures (std, RMSE), which are far from zero, must also agree within 5 % relative.
TEST_F(EmulatedCortexM4f, Table1SpreadFiguresAgreeWithin5PercentRelative) {
  ASSERT_TRUE(emulated_->error.empty()) << emulated_->error;
  for (const char* name : {"x_std", "x_rmse", "y_std", "y_rmse", "theta_std", "theta_rmse"}) {
    const double h = host_->at(name);
    EXPECT_NEAR(emulated(name), h, 0.05 * std::abs(h)) << name;
  }
}

TEST_F(EmulatedCortexM4f, ReachesTheGoal) {
  ASSERT_TRUE(emulated_->error.empty()) << emulated_->error;
  EXPECT_LE(emulated("goal_error"), 0.02)
      << "final pose " << emulated("final_x") << ", " << emulated("final_y");
}

TEST_F(EmulatedCortexM4f, MeetsTheSmoothnessBars) {
  ASSERT_TRUE(emulated_->error.empty()) << emulated_->error;
  std::cout << "saturation fraction host " << host_->at("saturation_fraction") << " emulated "
            << emulated("saturation_fraction") << "\nmean |du| host " << host_->at("mean_abs_du")
            << " emulated " << emulated("mean_abs_du") << "\n";
  EXPECT_LT(emulated("saturation_fraction"), 0.01);
  EXPECT_LE(emulated("mean_abs_du"), 0.5);
}

TEST_F(EmulatedCortexM4f, IdentificationErrorMatchesTheDoubleHostBuild) {
  ASSERT_TRUE(emulated_->error.empty()) << emulated_->error;
  for (int i = 1; i <= 7; ++i) {
    const std::string name = "id_rms_" + std::to_string(i);
    const double h = host_->at(name);
    const double e = emulated(name);
    std::cout << name << " host " << h << " emulated " << e << "\n";
    EXPECT_TRUE(within_tolerance(e, h)) << name << ": emulated " << e << " vs host " << h;
    // The drive neurons (4-7) also within 5 % relative. The pose neurons' errors (~1e-7 m) sit at float32's
    // resolution of a 3.8 m coordinate (2.4e-7) and differ by up to ~10 % from the double build.
    if (i >= 4) {
      EXPECT_NEAR(e, h, 0.05 * h) << name;
    }
  }
}

}  // namespace
