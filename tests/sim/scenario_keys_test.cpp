#include "scenario/scenario_keys.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "camera/stereo_camera.hpp"
#include "nodes/vision_references.hpp"
#include "runner/campaign.hpp"
#include "scenario/target_placement.hpp"

namespace diffbot::sim {
namespace {

/// The message of the ScenarioError f throws; a failure (and "") when it throws nothing.
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ScenarioError";
  return "";
}

std::string set_error(const std::string& key, const std::string& value) {
  Scenario s;
  return error_of([&] { set_scenario_key(s, key, value); });
}

std::string validate_error(const std::vector<std::string>& overrides) {
  Scenario s;
  for (const auto& o : overrides) apply_override(s, o);
  return error_of([&] { validate_scenario(s); });
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A key's default text is a number, a list of numbers, or something else (a name, an enum, a boolean).
bool is_number(const std::string& text) {
  char* end = nullptr;
  (void)std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size();
}
bool is_list(const std::string& text) { return !text.empty() && text.front() == '['; }
std::size_t list_size(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), ',') + 1);
}
/// The same number for every component of a key shaped like `shape`.
std::string like(const std::string& shape, const std::string& number) {
  if (!is_list(shape)) return number;
  std::string v;
  for (std::size_t i = 0; i < list_size(shape); ++i) {
    if (i) v += ',';
    v += number;
  }
  return v;
}

TEST(ScenarioKeys, PlantKeysChangeOnlyTheTruePlant) {
  Scenario s;
  set_scenario_key(s, "plant.Ra", "3.25");
  set_scenario_key(s, "plant.payload", "30");
  EXPECT_DOUBLE_EQ(s.plant.robot.Ra, 3.25);
  EXPECT_DOUBLE_EQ(s.plant.payload, 30.0);
  EXPECT_DOUBLE_EQ(s.ionc.nominal.Ra, 2.5) << "the controller keeps its nominal value";
}

TEST(ScenarioKeys, UnknownKeyIsAnErrorNamingIt) {
  EXPECT_TRUE(contains(set_error("plant.Rb", "1"), "'plant.Rb'"));
  EXPECT_THROW((void)scenario_key_range("plant.Rb"), ScenarioError);
}

TEST(ScenarioKeys, BadNumbersAreErrorsNamingKeyAndValue) {
  for (const char* bad : {"abc", "1.0x", "", "nan", "inf", "1e999"}) {
    const std::string e = set_error("plant.KT", bad);
    EXPECT_TRUE(contains(e, "plant.KT")) << e;
    EXPECT_TRUE(contains(e, scenario_key_range("plant.KT"))) << e;
  }
  EXPECT_TRUE(contains(set_error("plant.KT", "1.0x"), "1.0x"));
  Scenario s;
  EXPECT_THROW(set_scenario_key(s, "goal", "1,2"), ScenarioError);
  EXPECT_THROW(set_scenario_key(s, "goal", "1,,2"), ScenarioError);
  EXPECT_THROW(set_scenario_key(s, "plant.integrator", "rk5"), ScenarioError);
  EXPECT_THROW(set_scenario_key(s, "seed", "-1"), ScenarioError);
  EXPECT_THROW(apply_override(s, "plant.KT"), ScenarioError);
}

TEST(ScenarioKeys, VectorsAcceptCommasAndBrackets) {
  Scenario s;
  set_scenario_key(s, "goal", "[1, -2, 0.5]");
  EXPECT_EQ(s.goal, Eigen::Vector3d(1, -2, 0.5));
  apply_override(s, "start=0.1,0.2,0.3");
  EXPECT_EQ(s.start, Eigen::Vector3d(0.1, 0.2, 0.3));
}

TEST(ScenarioKeys, YamlFileRoundTripsThroughTheKeyList) {
  Scenario a;
  set_scenario_key(a, "plant.KT", "0.209");
  set_scenario_key(a, "controller.scalar", "float");
  const std::string path = ::testing::TempDir() + "/scenario_roundtrip.yaml";
  {
    std::ofstream f(path);
    for (const auto& [k, v] : scenario_keys(a)) f << "\"" << k << "\": " << v << "\n";
  }
  Scenario b;
  load_scenario_file(b, path);
  EXPECT_EQ(scenario_keys(a), scenario_keys(b));
  std::remove(path.c_str());
}

TEST(ScenarioKeys, NestedYamlMapsToDottedKeys) {
  const std::string path = ::testing::TempDir() + "/scenario_nested.yaml";
  {
    std::ofstream f(path);
    f << "plant:\n  Ra: 3.0\n  integrator: euler\ncontroller:\n  k1: [0.8, 0.8, 0.7]\n";
  }
  Scenario s;
  load_scenario_file(s, path);
  EXPECT_DOUBLE_EQ(s.plant.robot.Ra, 3.0);
  EXPECT_EQ(s.plant.integrator, Integrator::kEuler);
  EXPECT_DOUBLE_EQ(s.ionc.gains.k1(2), 0.7);
  std::remove(path.c_str());
}

TEST(ScenarioKeys, MissingFileAndUnknownFileKeyAreErrors) {
  Scenario s;
  EXPECT_THROW(load_scenario_file(s, "/nonexistent/scenario.yaml"), ScenarioError);
  const std::string path = ::testing::TempDir() + "/scenario_bad.yaml";
  {
    std::ofstream f(path);
    f << "plant:\n  Rq: 3.0\n";
  }
  const std::string e = error_of([&] { load_scenario_file(s, path); });
  EXPECT_TRUE(contains(e, "plant.Rq")) << e;
  EXPECT_TRUE(contains(e, path)) << e;
  std::remove(path.c_str());
}

TEST(ScenarioKeys, AnOutOfRangeValueInAFileNamesTheFileKeyAndRange) {
  const std::string path = ::testing::TempDir() + "/scenario_range.yaml";
  {
    std::ofstream f(path);
    f << "bus:\n  loss: 1.5\n";
  }
  Scenario s;
  EXPECT_EQ(error_of([&] { load_scenario_file(s, path); }),
            path + ": bus.loss = 1.5 is out of range: a probability in [0, 1]");
  std::remove(path.c_str());
}

TEST(ScenarioKeys, ThePaperScenarioFileIsTheBuiltInDefault) {
  Scenario file;
  load_scenario_file(file, DIFFBOT_SOURCE_DIR "/sim/scenarios/paper.yaml");
  EXPECT_EQ(scenario_keys(file), scenario_keys(Scenario{}));
}

TEST(ScenarioKeys, TheShippedScenariosAreValid) {
  EXPECT_NO_THROW(validate_scenario(Scenario{}));
  Scenario paper;
  load_scenario_file(paper, DIFFBOT_SOURCE_DIR "/sim/scenarios/paper.yaml");
  EXPECT_NO_THROW(validate_scenario(paper));
  // The campaign's overrides and a few runs' draws, each drawn value within its key's range.
  const CampaignSpec spec = load_campaign_file(DIFFBOT_SOURCE_DIR "/sim/scenarios/campaign.yaml", paper);
  for (unsigned i = 0; i < 20; ++i) {
    const Scenario s = campaign_scenario(spec, paper, i);
    EXPECT_NO_THROW(validate_scenario(s)) << "run " << i;
  }
}

// ---- ranges of single keys ----

TEST(ScenarioRanges, AProbabilityAboveOneNamesKeyValueAndRange) {
  EXPECT_EQ(set_error("bus.loss", "1.5"), "bus.loss = 1.5 is out of range: a probability in [0, 1]");
  EXPECT_EQ(set_error("bus.reorder", "-0.1"), "bus.reorder = -0.1 is out of range: a probability in [0, 1]");
  Scenario s;
  set_scenario_key(s, "bus.corruption", "1");
  set_scenario_key(s, "bus.duplication", "0");
  EXPECT_EQ(s.bus.corruption, 1.0);
}

TEST(ScenarioRanges, TimesAreNonNegativeAndWithinTheLongestRun) {
  for (const char* key : {"bus.enable_at", "disturbance.pulse_start", "vision.lost_duration"}) {
    const std::string e = set_error(key, "-1");
    EXPECT_TRUE(contains(e, std::string(key) + " = -1 is out of range")) << e;
    EXPECT_TRUE(contains(e, "[0, 1e6] s")) << e;
  }
  EXPECT_TRUE(contains(set_error("vision.reference_timeout", "0"), "(0, 1e6] s"));
}

TEST(ScenarioRanges, DurationAcceptsADayAndRefusesAbsurdRuns) {
  Scenario s;
  set_scenario_key(s, "duration", "86400");
  EXPECT_EQ(s.duration, 86400.0);
  EXPECT_NO_THROW(validate_scenario(s));
  EXPECT_EQ(set_error("duration", "1e12"), "duration = 1e12 is out of range: a run duration in (0, 1e6] s");
  EXPECT_TRUE(contains(set_error("duration", "0"), "(0, 1e6] s"));
  EXPECT_TRUE(contains(set_error("duration", "-5"), "duration = -5"));
}

TEST(ScenarioRanges, SamplingTimeIsPositiveAndAtMostOneSecond) {
  for (const char* bad : {"0", "-0.01", "2"}) {
    const std::string e = set_error("T", bad);
    EXPECT_TRUE(contains(e, std::string("T = ") + bad)) << e;
    EXPECT_TRUE(contains(e, "a sampling time in (0, 1] s")) << e;
  }
}

TEST(ScenarioRanges, SubstepsIsAWholeNumberUpToTenThousand) {
  // Was "is not an integer >= 1" for a value that is one, only too large.
  EXPECT_EQ(set_error("plant.substeps", "100000000"),
            "plant.substeps = 100000000 is out of range: a whole number of integration steps per control "
            "period in [1, 10000] (at least: more where the plant's fastest mode needs them)");
  EXPECT_TRUE(contains(set_error("plant.substeps", "1.5"), "plant.substeps = 1.5 is not a whole number"));
  EXPECT_TRUE(contains(set_error("plant.substeps", "0"), "[1, 10000]"));
  Scenario s;
  set_scenario_key(s, "plant.substeps", "10000");
  EXPECT_EQ(s.plant.substeps, 10000);
}

TEST(ScenarioRanges, PhysicalParametersHaveTheSignPhysicsNeeds) {
  EXPECT_EQ(set_error("plant.mc", "0"), "plant.mc = 0 is out of range: a body mass in (0, 1e5] kg");
  EXPECT_TRUE(contains(set_error("plant.La", "-0.048"), "an armature inductance in (0, 100] H"));
  EXPECT_TRUE(contains(set_error("controller.nominal.Ra", "0"), "controller.nominal.Ra = 0"));
  EXPECT_TRUE(contains(set_error("plant.d11", "-0.1"), "a wheel damping in [0, 1e6] N m s/rad"));
  EXPECT_TRUE(contains(set_error("plant.payload", "-1"), "a payload mass in [0, 1e5] kg"));
  EXPECT_TRUE(contains(set_error("plant.u_max", "0"), "a supply voltage in (0, 10000] V"));
  Scenario s;
  set_scenario_key(s, "plant.d11", "0");  // an undamped wheel is a valid model
  set_scenario_key(s, "plant.mw", "0");
  EXPECT_NO_THROW(validate_scenario(s));
}

TEST(ScenarioRanges, ControllerGainsAreWhatConfigureAccepts) {
  // The block transform contracts per tick: |k| < 1, both signs.
  const std::string e = set_error("controller.k1", "0.7,1,0.7");
  EXPECT_TRUE(contains(e, "controller.k1 = 0.7,1,0.7 is out of range")) << e;
  EXPECT_TRUE(contains(e, "each component a contraction factor per tick in (-1, 1)")) << e;
  EXPECT_TRUE(contains(set_error("nbc.k3", "0.5,-1"), "nbc.k3"));
  EXPECT_TRUE(contains(set_error("controller.P", "0"), "a CLF weight in (0, 1e9]"));
  EXPECT_TRUE(contains(set_error("controller.ekf3.r", "0"), "controller.ekf3.r = 0"));
  EXPECT_TRUE(contains(set_error("nbc.ekf_wheel.eta", "0"), "a learning rate in (0, 100]"));
  EXPECT_TRUE(contains(set_error("hosm.lambda", "0"), "a sliding-surface slope in (0, 1e6] 1/s"));
  EXPECT_TRUE(contains(set_error("pi.k_y", "-1"), "a Kanayama gain in [0, 1e6] 1/m^2"));
  EXPECT_TRUE(contains(set_error("nbc.k_lateral", "-1"), "nbc.k_lateral = -1"));
  Scenario s;
  for (const char* o : {"controller.k1=-0.999,0.999,0", "controller.k2=-0.5,0.999", "nbc.k3=-0.999,0.999",
                        "controller.ekf1.q=0", "hosm.wheel_bound=0", "pi.k_x=0", "pi.tracking_time=0"})
    apply_override(s, o);
  EXPECT_NO_THROW(validate_scenario(s)) << "every controller configures with these";
}

TEST(ScenarioRanges, NamesEnumsAndBooleansNameTheirChoices) {
  EXPECT_EQ(set_error("plant.integrator", "rk5"), "plant.integrator = rk5 is not one of rk4|euler");
  EXPECT_TRUE(
      contains(set_error("drive.sync", "maybe"), "drive.sync = maybe is not a boolean: true or false"));
  EXPECT_TRUE(contains(set_error("name", ""), "name = '' is not valid"));
}

/// The value --list-keys prints for `key`.
std::string get_scenario_key(const Scenario& s, const std::string& key) {
  for (const auto& [k, v] : scenario_keys(s))
    if (k == key) return v;
  ADD_FAILURE() << "no key " << key;
  return "";
}

TEST(ScenarioKeys, PlannerTypeIsPaperByDefaultOrPose) {
  Scenario s;
  EXPECT_EQ(s.planner.type, core::PlannerType::kPaper);
  EXPECT_EQ(get_scenario_key(s, "planner.type"), "paper");
  set_scenario_key(s, "planner.type", "pose");
  EXPECT_EQ(s.planner.type, core::PlannerType::kPose);
  EXPECT_EQ(set_error("planner.type", "line"), "planner.type = line is not one of paper|pose");
  EXPECT_TRUE(contains(set_error("planner.pose.gamma", "0"), "planner.pose.gamma"));
}

TEST(ScenarioKeys, TheDefaultBoardAtThePaperGoalIsTheRenderersBoard) {
  const Scenario paper;
  const PlanarTarget renderer{};
  const StereoCameraConfig c = camera_config_for(paper);
  EXPECT_EQ(c.target.position.x(), renderer.position.x());  // exactly: the paper's figures must not move
  EXPECT_EQ(c.target.position.y(), renderer.position.y());
  EXPECT_EQ(c.target.facing, renderer.facing);
}

TEST(ScenarioKeys, TheBoardStandsInFrontOfAnyGoalUnlessPlaced) {
  Scenario s;
  set_scenario_key(s, "goal", "1,2,1.5707963267948966");
  set_scenario_key(s, "vision.target.distance", "2");
  Eigen::Vector3d b = target_placement(s);
  EXPECT_NEAR(b(0), 1.0, 1e-12);
  EXPECT_NEAR(b(1), 4.0, 1e-12);
  EXPECT_NEAR(b(2), -1.5707963267948966, 1e-12);
  EXPECT_EQ(get_scenario_key(s, "vision.target.y"), "4");  // the placement in effect
  set_scenario_key(s, "vision.target.x", "-3");            // overrides x only
  b = target_placement(s);
  EXPECT_EQ(b(0), -3.0);
  EXPECT_NEAR(b(1), 4.0, 1e-12);
  set_scenario_key(s, "vision.target.facing", "0.5");
  EXPECT_EQ(target_placement(s)(2), 0.5);
  EXPECT_TRUE(contains(set_error("vision.target.facing", "9"), "vision.target.facing"));
  EXPECT_TRUE(contains(set_error("vision.target.distance", "-1"), "vision.target.distance"));
  Scenario far;  // the placement in effect is range-checked too: it must cover every goal
  set_scenario_key(far, "goal", "1e6,-1e6,0.785");
  set_scenario_key(far, "vision.target.distance", "1000");
  EXPECT_NO_THROW(validate_scenario(far));
}

// Every key: its default is accepted, and a value far out of range (and NaN for numbers) is refused with a
// message naming the key and its range. A key registered without a real range fails here.
TEST(ScenarioRanges, EveryKeyAcceptsItsDefaultAndRefusesOutOfRangeValues) {
  const Scenario defaults;
  const auto keys = scenario_keys(defaults);
  ASSERT_GT(keys.size(), 100u);
  for (const auto& [key, value] : keys) {
    SCOPED_TRACE(key + " = " + value);
    const std::string range = scenario_key_range(key);
    EXPECT_FALSE(range.empty());
    Scenario s;
    ASSERT_NO_THROW(set_scenario_key(s, key, value));
    EXPECT_EQ(scenario_keys(s), keys) << "the default reads back unchanged";

    std::vector<std::string> bad;
    if (is_number(value) || is_list(value)) {
      for (const char* n : {"nan", "inf", "-inf"}) {
        const std::string e = set_error(key, like(value, n));
        EXPECT_TRUE(contains(e, key + " = ") && contains(e, range)) << e;
      }
      bad = {like(value, "-1e300"), like(value, "1e300")};
    } else {
      bad = {"", "\x01"};
    }
    bool refused = false;
    for (const std::string& b : bad) {
      Scenario t;
      try {
        set_scenario_key(t, key, b);
      } catch (const ScenarioError& e) {
        refused = true;
        EXPECT_TRUE(contains(e.what(), key + " = ")) << e.what();
        EXPECT_TRUE(contains(e.what(), range)) << e.what();
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line";
      }
    }
    EXPECT_TRUE(refused) << "no value out of range was refused";
  }
}

// A value the key table accepts must not fail later in a controller's or the plant's configure(): try a
// spread of values on every numeric key, one key at a time.
TEST(ScenarioRanges, EveryAcceptedValueConfiguresThePlantAndEveryController) {
  std::vector<std::string> probes;
  for (double m :
       {1e-9, 1e-6, 1e-3, 0.01, 0.1, 0.5, 0.999, 1.0, 2.0, 10.0, 100.0, 1e3, 1e4, 1e5, 1e6, 1e9, 1e15}) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", m);
    probes.push_back(buf);
    probes.push_back(std::string("-") + buf);
  }
  probes.push_back("0");
  unsigned accepted = 0;
  for (const auto& [key, value] : scenario_keys(Scenario{})) {
    if (!is_number(value) && !is_list(value)) continue;
    for (const std::string& p : probes) {
      Scenario s;
      try {
        set_scenario_key(s, key, like(value, p));
      } catch (const ScenarioError&) {
        continue;
      }
      ++accepted;
      try {
        validate_scenario(s);
      } catch (const ScenarioError& e) {
        // Constraints between keys may refuse a lone change (a T the micro step does not divide); the
        // controllers and the plant must not.
        const std::string m = e.what();
        EXPECT_FALSE(contains(m, "refuses") || contains(m, "input gains")) << key << " = " << p << ": " << m;
      }
    }
  }
  EXPECT_GT(accepted, 1000u);
}

// ---- constraints between keys ----

TEST(ScenarioValidate, TheMicroStepMustDivideTAndThePhase) {
  std::string e = validate_error({"T=0.0101"});
  EXPECT_TRUE(contains(e, "T = 0.0101 s") && contains(e, "bus.micro_step_us = 500 us")) << e;
  e = validate_error({"bus.micro_step_us=300"});
  EXPECT_TRUE(contains(e, "T = 0.01 s") && contains(e, "bus.micro_step_us = 300 us")) << e;
  e = validate_error({"bus.controller_phase_us=700"});
  EXPECT_TRUE(contains(e, "bus.controller_phase_us = 700 us") && contains(e, "bus.micro_step_us")) << e;
  e = validate_error({"bus.controller_phase_us=10000"});
  EXPECT_TRUE(contains(e, "bus.controller_phase_us = 10000 us is not less than T = 0.01 s")) << e;
  e = validate_error({"bus.clear_at=9.0001"});
  EXPECT_TRUE(contains(e, "bus.clear_at = 9.0001 s") && contains(e, "bus.micro_step_us")) << e;
  Scenario s;
  e = validate_error({"bus.sync_deadline_us=10000"});
  EXPECT_TRUE(contains(e, "bus.sync_deadline_us = 10000 us is not less than T = 0.01 s")) << e;
  e = validate_error({"T=0.001", "bus.micro_step_us=100"});
  EXPECT_TRUE(contains(e, "bus.sync_deadline_us = 1000 us is not less than T = 0.001 s")) << e;
  for (const char* o : {"T=0.001", "bus.micro_step_us=100", "bus.controller_phase_us=300",
                        "bus.sync_deadline_us=600", "bus.clear_at=9.0001", "bus.estop_at=12"})
    apply_override(s, o);
  EXPECT_NO_THROW(validate_scenario(s));
}

TEST(ScenarioValidate, IoncExperimentsRunInDoubleOnly) {
  const std::string e = validate_error({"controller.scalar=float", "controller.feedforward=false"});
  EXPECT_TRUE(contains(e, "controller.scalar = float runs IONC as flashed") &&
              contains(e, "controller.feedforward"))
      << e;
  Scenario s;
  apply_override(s, "controller.feedforward=false");
  EXPECT_NO_THROW(validate_scenario(s)) << "in double the experiment instantiation runs it";
  apply_override(s, "controller.scalar=float");
  apply_override(s, "controller.type=pi");
  EXPECT_NO_THROW(validate_scenario(s)) << "the switch is IONC's only";
}

TEST(ScenarioValidate, TheReferenceResumesAfterItStops) {
  const std::string e = validate_error({"bus.reference_stop_at=8", "bus.reference_resume_at=5"});
  EXPECT_TRUE(contains(e, "bus.reference_resume_at = 5 s") && contains(e, "bus.reference_stop_at = 8 s"))
      << e;
  Scenario s;
  apply_override(s, "bus.reference_stop_at=8");
  apply_override(s, "bus.reference_resume_at=9");
  EXPECT_NO_THROW(validate_scenario(s));
}

TEST(ScenarioValidate, ARunHasAtLeastOneAndAtMostAHundredMillionTicks) {
  std::string e = validate_error({"duration=0.001"});
  EXPECT_TRUE(contains(e, "duration = 0.001 s and T = 0.01 s")) << e;
  e = validate_error({"duration=1e6", "T=0.001"});
  EXPECT_TRUE(contains(e, "duration = 1e6 s and T = 0.001 s") && contains(e, "1 to 1e8")) << e;
  Scenario s;
  apply_override(s, "duration=1e6");
  EXPECT_NO_THROW(validate_scenario(s));
}

TEST(ScenarioValidate, TheEncoderMustResolveTheWheelSpeedLimit) {
  const std::string e = validate_error({"bus.counts_per_rev=1e9"});
  EXPECT_TRUE(contains(e, "bus.counts_per_rev") && contains(e, "reference.wheel_speed_max")) << e;
}

TEST(ScenarioValidate, IoncInputGainsTheControllerCannotUseNameTheKeys) {
  const std::string e = validate_error(
      {"controller.input_gains=zoh", "controller.nominal.La=1e-9", "controller.nominal.Ra=1e-9"});
  EXPECT_TRUE(contains(e, "controller.nominal.*") && contains(e, "controller.input_gains = zoh") &&
              contains(e, "T = 0.01 s"))
      << e;
}

TEST(ScenarioValidate, ValuesWrittenPastTheKeysAreCheckedToo) {
  Scenario s;
  s.goal = parse_vector3("--goal", "1e9, 0, 0");
  std::string e = error_of([&] { validate_scenario(s); });
  EXPECT_TRUE(contains(e, "goal = [1e9, 0, 0] is out of range")) << e;
  EXPECT_TRUE(contains(e, scenario_key_range("goal"))) << e;
  s = Scenario{};
  s.bus.loss = std::nan("");
  e = error_of([&] { validate_scenario(s); });
  EXPECT_TRUE(contains(e, "bus.loss = nan") && contains(e, "a probability in [0, 1]")) << e;
  EXPECT_THROW((void)parse_vector3("--goal", "1,2"), ScenarioError);
}

// ---- printing ----

TEST(ScenarioPrinting, NumbersAreTheShortestTextThatReadsBack) {
  const auto keys = scenario_keys(Scenario{});
  auto value_of = [&keys](const std::string& key) {
    for (const auto& [k, v] : keys)
      if (k == key) return v;
    return std::string("?");
  };
  EXPECT_EQ(value_of("goal"), "[3.8, -0.8, 0]");
  EXPECT_EQ(value_of("T"), "0.01");
  EXPECT_EQ(value_of("plant.KT"), "0.2613");
  EXPECT_EQ(value_of("bus.counts_per_rev"), "256204.8");
  EXPECT_EQ(value_of("controller.ekf1.p0"), "1e8");
  Scenario s;
  s.plant.robot.KT = 0.1 + 0.2;
  s.disturbance.pulse_torque = Eigen::Vector2d(1.0 / 3.0, -2.5e-7);
  const auto printed = scenario_keys(s);
  for (const auto& [k, v] : printed) {
    if (k == "plant.KT") {
      EXPECT_EQ(v, "0.30000000000000004");
    }
    if (k == "disturbance.pulse_torque") {
      EXPECT_EQ(v, "[0.3333333333333333, -2.5e-7]");
    }
  }
}

// Every numeric key, nudged to its neighbouring double: the printed text sets exactly that double again.
TEST(ScenarioPrinting, EveryNumberRoundTripsBitForBit) {
  auto components = [](const std::string& text) {
    std::string t = text;
    if (is_list(t)) t = t.substr(1, t.size() - 2);
    std::vector<double> out;
    std::size_t at = 0;
    while (at <= t.size()) {
      const std::size_t comma = std::min(t.find(',', at), t.size());
      out.push_back(std::strtod(t.substr(at, comma - at).c_str(), nullptr));
      at = comma + 1;
    }
    return out;
  };
  unsigned checked = 0;
  for (const auto& [key, value] : scenario_keys(Scenario{})) {
    if (!is_number(value) && !is_list(value)) continue;
    if (key == "seed" || key == "plant.substeps" || key == "bus.micro_step_us" ||
        key == "bus.controller_phase_us")
      continue;  // integers: no neighbouring double to take
    std::vector<double> nudged = components(value);
    std::string text;
    char buf[64];
    for (std::size_t i = 0; i < nudged.size(); ++i) {
      // Towards zero stays inside every range whose bound the default is not; a zero default moves up.
      nudged[i] = nudged[i] == 0.0 ? std::nextafter(0.0, 1.0) : std::nextafter(nudged[i], 0.0);
      std::snprintf(buf, sizeof buf, "%.17g", nudged[i]);
      if (i) text += ',';
      text += buf;
    }
    Scenario a;
    try {
      set_scenario_key(a, key, text);
    } catch (const ScenarioError&) {
      continue;  // a lower bound of 0 excluded, or a denormal below a bound
    }
    std::string printed;
    for (const auto& [k, v] : scenario_keys(a))
      if (k == key) printed = v;
    const std::vector<double> read = components(printed);
    ASSERT_EQ(read.size(), nudged.size()) << key;
    for (std::size_t i = 0; i < read.size(); ++i)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(read[i]), std::bit_cast<std::uint64_t>(nudged[i]))
          << key << " printed " << printed;
    Scenario b;
    set_scenario_key(b, key, printed);
    EXPECT_EQ(scenario_keys(b), scenario_keys(a)) << key;
    ++checked;
  }
  EXPECT_GT(checked, 100u);
}

// ---- seeds ----

TEST(ParseSeed, AcceptsTheWholeUnsignedRange) {
  EXPECT_EQ(parse_seed("--seed", "0"), 0u);
  EXPECT_EQ(parse_seed("--seed", " 42 "), 42u);
  EXPECT_EQ(parse_seed("--seed", "18446744073709551615"), std::numeric_limits<std::uint64_t>::max());
  Scenario s;
  set_scenario_key(s, "seed", "18446744073709551615");
  EXPECT_EQ(s.seed, std::numeric_limits<std::uint64_t>::max());
  for (const auto& [k, v] : scenario_keys(s))
    if (k == "seed") {
      EXPECT_EQ(v, "18446744073709551615");
    }
}

TEST(ParseSeed, RefusesNegativesFractionsGarbageAndOverflowNamingTheRange) {
  const std::string range = "an integer in [0, 18446744073709551615]";
  EXPECT_EQ(error_of([] { (void)parse_seed("--seed", "-1"); }), "--seed = -1 is out of range: " + range);
  EXPECT_EQ(error_of([] { (void)parse_seed("--seed", "18446744073709551616"); }),
            "--seed = 18446744073709551616 is out of range: " + range);
  for (const char* bad : {"1.5", "1e3", "abc", "", "+1", "0x10", "12 34", "1.0"}) {
    const std::string e = error_of([bad] { (void)parse_seed("--seed", bad); });
    EXPECT_TRUE(contains(e, "--seed = ") && contains(e, range)) << bad << ": " << e;
  }
  EXPECT_TRUE(contains(set_error("seed", "-1"), "seed = -1 is out of range: " + range));
}

TEST(ScenarioKeys, TheSwitchesBackToThePrintedFormSetTheirSettings) {
  Scenario s;
  for (const char* o :
       {"controller.structure=paper", "controller.known_structure=false", "controller.initial_weights=random",
        "controller.initial_weight_bound=0.25", "controller.input_gains=printed",
        "reference.limit_twist=false", "planner.geometry=rig"})
    apply_override(s, o);
  validate_scenario(s);
  EXPECT_EQ(s.ionc.structure, core::IoncStructure::kPaper);
  EXPECT_FALSE(s.ionc.rhonn.known_structure);
  EXPECT_TRUE(s.ionc.rhonn.random_initial_weights);
  EXPECT_EQ(s.ionc.rhonn.initial_weight_bound, 0.25);
  EXPECT_EQ(s.ionc.input_gains, core::InputGainModel::kPrinted);
  EXPECT_FALSE(s.limits.enabled);
  EXPECT_EQ(s.planner_geometry, PlannerGeometry::kRig);
  // Without the limiter the planner's omega_r is not clamped either.
  EXPECT_TRUE(std::isinf(scenario_planner(s).omega_max));
  EXPECT_EQ(scenario_planner(Scenario{}).omega_max, Scenario{}.planner.omega_max);
  // The identifier's draw follows the scenario's seed.
  Scenario other = s;
  other.seed = s.seed + 1;
  EXPECT_NE(scenario_ionc(s).rhonn.weight_seed, scenario_ionc(other).rhonn.weight_seed);
  EXPECT_THROW(apply_override(s, "controller.structure=printed"), ScenarioError);
}

}  // namespace
}  // namespace diffbot::sim
