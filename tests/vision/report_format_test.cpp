#include "diffbot/vision/report_format.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace diffbot::vision {
namespace {

FrameReport good() {
  FrameReport r;
  r.frame = 3;
  r.t = 0.1;
  r.estimate.ok = true;
  r.estimate.reason = EstimateReason::kOk;
  r.estimate.pose = {-3.8, 0.8, 0.01};
  r.estimate.feature_count = 5;
  r.estimate.left_circles = r.estimate.right_circles = 5;
  r.estimate.fit_rms = 2e-5;
  r.sent = true;
  r.plan.twist = {0.2, -0.6};
  r.plan.phase = core::PlannerPhase::kCruise;
  return r;
}

FrameReport bad() {
  FrameReport r;
  r.frame = 4;
  r.t = 0.133;
  r.estimate.reason = EstimateReason::kMismatchedCounts;
  r.estimate.left_circles = 5;
  r.estimate.right_circles = 4;
  return r;
}

TEST(ReportFormat, TextOfAGoodFrameShowsPoseAndReference) {
  const std::string s = format_text(good());
  EXPECT_NE(s.find("frame 3"), std::string::npos);
  EXPECT_NE(s.find("x=-3.8000"), std::string::npos);
  EXPECT_NE(s.find("y=+0.8000"), std::string::npos);
  EXPECT_NE(s.find("v_r=+0.2000"), std::string::npos);
  EXPECT_NE(s.find("omega_r=-0.6000"), std::string::npos);
  EXPECT_NE(s.find("cruise"), std::string::npos);
}

TEST(ReportFormat, TextOfABadFrameSaysWhyAndThatNothingWasSent) {
  const std::string s = format_text(bad());
  EXPECT_NE(s.find("no-estimate reason=mismatched_counts left=5 right=4"), std::string::npos);
  EXPECT_NE(s.find("no reference sent"), std::string::npos);
  EXPECT_EQ(s.find("v_r"), std::string::npos);
}

TEST(ReportFormat, ABridgedFrameShowsThePropagatedPoseAndItsReference) {
  FrameReport r = bad();
  r.sent = r.bridged = true;
  r.bridged_pose = {-1.25, 0.5, 0.1};
  r.plan.twist = {0.15, 0.3};
  const std::string s = format_text(r);
  EXPECT_NE(s.find("no-estimate reason=mismatched_counts bridged x=-1.2500 y=+0.5000"), std::string::npos);
  EXPECT_NE(s.find("v_r=+0.1500"), std::string::npos);
  EXPECT_EQ(s.find("no reference sent"), std::string::npos);
  const auto j = nlohmann::json::parse(format_json(r, "can"));
  EXPECT_EQ(j["ok"], false);
  EXPECT_DOUBLE_EQ(j["bridged"]["x"].get<double>(), -1.25);
  EXPECT_DOUBLE_EQ(j["v_r"].get<double>(), 0.15);
  // Frames that were not bridged keep their former fields only.
  EXPECT_FALSE(nlohmann::json::parse(format_json(bad(), "can")).contains("bridged"));
  EXPECT_FALSE(nlohmann::json::parse(format_json(good(), "can")).contains("bridged"));
}

TEST(ReportFormat, JsonCarriesTheSameFields) {
  const auto j = nlohmann::json::parse(format_json(good(), "render:0,0,0"));
  EXPECT_EQ(j["frame"], 3);
  EXPECT_EQ(j["ok"], true);
  EXPECT_EQ(j["reason"], "ok");
  EXPECT_EQ(j["source"], "render:0,0,0");
  EXPECT_DOUBLE_EQ(j["pose"]["x"].get<double>(), -3.8);
  EXPECT_DOUBLE_EQ(j["v_r"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(j["omega_r"].get<double>(), -0.6);
  EXPECT_EQ(j["sent"], true);
  const auto b = nlohmann::json::parse(format_json(bad(), "a.png,b.png"));
  EXPECT_EQ(b["ok"], false);
  EXPECT_EQ(b["reason"], "mismatched_counts");
  EXPECT_TRUE(b["pose"].is_null());
  EXPECT_TRUE(b["v_r"].is_null());
  EXPECT_EQ(b["sent"], false);
}

TEST(ReportFormat, EveryReasonHasAName) {
  for (int k = 0; k <= static_cast<int>(EstimateReason::kFitResidual); ++k) {
    EXPECT_STRNE(to_string(static_cast<EstimateReason>(k)), "?");
  }
}

}  // namespace
}  // namespace diffbot::vision
