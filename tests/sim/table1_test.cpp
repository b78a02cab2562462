// Table 1 for every controller and row: what it prints, its JSON, and IONC against the paper's row.

#include "runner/table1.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "runner/ablation.hpp"
#include "scenario/scenario_keys.hpp"

namespace diffbot::sim {
namespace {

// As diffbot-sim --table1 runs it: the planner fed by the true pose.
Scenario truth_fed() {
  Scenario s;
  s.references = ReferenceMode::kTruth;
  return s;
}

const std::vector<Table1Entry>& full_table() {
  static const std::vector<Table1Entry> t =
      run_table1(truth_fed(), default_table1_rows(), all_controllers(), 2);
  return t;
}

TEST(Table1, HasTheRobustnessRowsFirstAndOneOverTheBus) {
  const auto rows = default_table1_rows();
  ASSERT_GE(rows.size(), 3u);
  EXPECT_FALSE(rows[0].bus || rows[1].bus || rows[2].bus);
  EXPECT_TRUE(rows.back().bus);
  EXPECT_TRUE(rows[0].overrides.empty());
  EXPECT_EQ(rows[1].overrides, std::vector<std::string>{"plant.payload=30"});
  EXPECT_EQ(rows[2].overrides, (std::vector<std::string>{"plant.Ra=3.25", "plant.KT=0.209"}));
}

TEST(Table1, PrintsEveryControllerOnEveryRowWithThePaperBeside) {
  const auto& t = full_table();
  ASSERT_EQ(t.size(), default_table1_rows().size() * all_controllers().size());
  std::ostringstream out;
  print_table1(out, t);
  const std::string text = out.str();
  for (const auto& row : default_table1_rows()) EXPECT_NE(text.find(row.name), std::string::npos) << row.name;
  for (ControllerType c : all_controllers())
    EXPECT_NE(text.find(std::string("  ") + controller_name(c) + " "), std::string::npos)
        << controller_name(c);
  EXPECT_NE(text.find("+0.0034 / 0.0398"), std::string::npos);
  EXPECT_NE(text.find("-0.0149 / 0.0894"), std::string::npos);
  EXPECT_NE(text.find("-0.0223 / 0.0967"), std::string::npos);
}

TEST(Table1, JsonHasOneObjectPerRunWithTheSingleRunKeys) {
  const auto& t = full_table();
  const auto j = table1_json(t);
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), t.size());
  for (const auto& e : j) {
    for (const char* k : {"controller", "scenario", "tracking_error", "saturation_fraction", "mean_abs_du",
                          "identification_rms", "goal_error", "ticks", "row", "bus"})
      EXPECT_TRUE(e.contains(k)) << k;
    EXPECT_EQ(e.contains("paper"), e["controller"] != "pi") << e["controller"];
  }
  EXPECT_EQ(j[0]["controller"], "ionc");
  EXPECT_EQ(j[1]["controller"], "nbc");
  EXPECT_EQ(j[0]["row"], "nominal");
}

TEST(Table1, OurIoncRowBeatsThePublishedIoncRowOnEveryAxis) {
  for (const Table1Entry& e : full_table()) {
    if (e.controller != ControllerType::kIonc || e.row != "nominal") continue;
    for (unsigned a = 0; a < 3; ++a) {
      EXPECT_LT(std::abs(e.result.summary.tracking[a].mean), 0.0034) << "axis " << a;
      EXPECT_LT(e.result.summary.tracking[a].std, 0.0398) << "axis " << a;
    }
  }
}

TEST(Table1, EveryControllerMeetsTheSmoothnessBarsInTheNominalRow) {
  for (const Table1Entry& e : full_table()) {
    if (e.row != "nominal") continue;
    EXPECT_LT(e.result.summary.saturation_fraction, 0.01) << controller_name(e.controller);
    EXPECT_LE(e.result.summary.mean_abs_du, 0.5) << controller_name(e.controller);
    EXPECT_LE(e.result.summary.goal_error, 0.02) << controller_name(e.controller);
  }
}

TEST(Table1, ResultsDoNotDependOnTheThreadCount) {
  Scenario base = truth_fed();
  base.duration = 3.0;
  const auto one = run_table1(base, default_table1_rows(), all_controllers(), 1);
  const auto two = run_table1(base, default_table1_rows(), all_controllers(), 2);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    for (unsigned a = 0; a < 3; ++a)
      EXPECT_EQ(one[i].result.summary.tracking[a].std, two[i].result.summary.tracking[a].std);
  }
}

TEST(Table1, SigmaRatioIsIoncOverTheOther) {
  const auto& t = full_table();
  const auto r = sigma_ratio(t, "nominal", ControllerType::kPi);
  for (const Table1Entry& e : t) {
    if (e.row != "nominal" || e.controller != ControllerType::kIonc) continue;
    for (const Table1Entry& o : t) {
      if (o.row == "nominal" && o.controller == ControllerType::kPi) {
        EXPECT_DOUBLE_EQ(r[0], e.result.summary.tracking[0].std / o.result.summary.tracking[0].std);
      }
    }
  }
}

TEST(Table1, ABadRowKeyNamesTheKey) {
  try {
    (void)run_table1(Scenario{}, {{"bad", {"plant.nope=1"}}}, all_controllers(), 1);
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("plant.nope"), std::string::npos);
  }
}

TEST(Ablation, OursFirstThenOneSwitchPerRowThenAllTogether) {
  const auto rows = default_ablation_rows();
  ASSERT_GE(rows.size(), 3u);
  EXPECT_TRUE(rows.front().overrides.empty());
  const auto keys_of = [](const Table1Row& row) {
    Scenario s;
    for (const auto& o : row.overrides) apply_override(s, o);
    validate_scenario(s);
    return scenario_keys(s);
  };
  const auto ours = keys_of(rows.front());
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_NE(keys_of(rows[i]), ours) << rows[i].name << " switches something";
  }
  // The last row holds every single switch except the ones structure = paper covers.
  const auto& all = rows.back().overrides;
  for (const char* o :
       {"controller.structure=paper", "reference.limit_twist=false", "controller.twist_ahead=false",
        "controller.look_ahead=hold", "planner.geometry=rig", "plant.integrator=euler"})
    EXPECT_NE(std::find(all.begin(), all.end(), o), all.end()) << o;
}

TEST(Ablation, JsonHasTheSingleRunKeysPlusTheRowAndDoesNotDependOnTheThreadCount) {
  Scenario base = truth_fed();
  base.duration = 1.0;
  auto rows = default_ablation_rows();
  rows = {rows.front(), rows[1], rows.back()};
  const auto one = ablation_json(run_ablation(base, rows, 1));
  const auto two = ablation_json(run_ablation(base, rows, 2));
  EXPECT_EQ(one.dump(), two.dump());
  ASSERT_EQ(one.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(one[i]["ablation"]["name"], rows[i].name);
    EXPECT_EQ(one[i]["ablation"]["overrides"].size(), rows[i].overrides.size());
    EXPECT_TRUE(one[i].contains("tracking_error") && one[i].contains("clf_violations"));
  }
  EXPECT_NE(one[0]["tracking_error"].dump(), one[2]["tracking_error"].dump());
  std::ostringstream text;
  print_ablation(text, run_ablation(base, rows, 2));
  for (const auto& r : rows) EXPECT_NE(text.str().find(r.name), std::string::npos) << r.name;
}

}  // namespace
}  // namespace diffbot::sim
