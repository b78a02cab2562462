// Runs diffbot-render-chessboards, diffbot-calibrate and diffbot-vision-sim --calibration as processes: the
// chain a user runs without cameras, and bad input.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "diffbot/vision/png_io.hpp"

namespace {

struct Result {
  int status = -1;
  std::string out;
};

Result run_program(const std::string& program, const std::string& args, bool keep_stderr = false) {
  const std::string cmd = program + " " + args + (keep_stderr ? " 2>&1" : " 2>/dev/null");
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

Result run(const std::string& args) { return run_program(DIFFBOT_VISION_SIM_CLI, args); }
Result render(const std::string& args) { return run_program(DIFFBOT_RENDER_CHESSBOARDS_CLI, args); }
Result calibrate(const std::string& args, bool keep_stderr = false) {
  return run_program(DIFFBOT_CALIBRATE_CLI, args, keep_stderr);
}

std::filesystem::path temp_dir(const char* name) {
  auto d =
      std::filesystem::temp_directory_path() / ("diffbot_calibrate_cli_" + std::to_string(::getpid()) + name);
  std::filesystem::remove_all(d);
  return d;
}

// Rendered chessboards of the distorted example rig -> diffbot-calibrate -> diffbot-vision --calibration on
// rendered targets of the same rig: the chain as a user runs it.
TEST(CalibrateCli, RenderedPairsCalibrateAndTheNodeUsesTheCalibration) {
  const auto dir = temp_dir("chess");
  ASSERT_EQ(render("--dir " + dir.string() + " --count 20 --board 9x6 --square 0.06").status, 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "left_019.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "truth.json"));
  const std::string yaml = (dir / "stereo.yaml").string();
  const Result c = calibrate("--dir " + dir.string() + " --board 9x6 --square 0.06 --json --out " + yaml);
  ASSERT_EQ(c.status, 0) << c.out;
  const auto j = nlohmann::json::parse(c.out);
  EXPECT_GT(j["rms_px"].get<double>(), 0.0);
  EXPECT_LT(j["rms_px"].get<double>(), 0.3);
  EXPECT_EQ(j["pairs"].size(), 20U);
  EXPECT_NEAR(j["left"]["fx"].get<double>(), 400.0, 2.0);
  EXPECT_NEAR(j["baseline_m"].get<double>(), 0.302, 0.001);
  EXPECT_NE(j["left"]["D"][4].get<double>(), 0.0);
  // --fix-k3 holds k3 at zero in both cameras.
  const Result k3 =
      calibrate("--dir " + dir.string() + " --board 9x6 --square 0.06 --json --fix-k3 --out " + yaml);
  ASSERT_EQ(k3.status, 0) << k3.out;
  const auto jk = nlohmann::json::parse(k3.out);
  EXPECT_EQ(jk["left"]["D"][4].get<double>(), 0.0);
  EXPECT_EQ(jk["right"]["D"][4].get<double>(), 0.0);
  // The same with globs, as text: per-pair lines and the RMS line.
  const Result t = calibrate("--left '" + (dir / "left_*.png").string() + "' --right '" +
                             (dir / "right_*.png").string() + "' --board 9x6 --square 0.06 --out " + yaml);
  ASSERT_EQ(t.status, 0);
  EXPECT_NE(t.out.find("pair 19 "), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("RMS reprojection error"), std::string::npos) << t.out;

  const std::string scene = "--render-lens-example --noise 0 --desired-render 3.8,-0.8,0 --render 0,0,0 ";
  const Result raw = run(scene);
  EXPECT_EQ(raw.status, 2) << "uncalibrated distorted pair accepted: " << raw.out;
  const Result v = run(scene + "--calibration " + yaml);
  ASSERT_EQ(v.status, 0) << v.out;
  double x = 0, y = 0;
  ASSERT_EQ(std::sscanf(v.out.c_str(), "frame 0 t=0.000 ok x=%lf y=%lf", &x, &y), 2) << v.out;
  EXPECT_NEAR(x, -3.8, 0.03);
  EXPECT_NEAR(y, 0.8, 0.03);
  std::filesystem::remove_all(dir);
}

TEST(CalibrateCli, BadInputIsOneLineNamingItAndExit2) {
  const auto dir = temp_dir("badcal");
  std::filesystem::create_directories(dir);
  const std::string out = " --out " + (dir / "x.yaml").string();
  // Missing files.
  Result r = calibrate("--left '" + (dir / "nothing_*.png").string() + "' --right '" +
                           (dir / "nothing_*.png").string() + "'" + out,
                       true);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("nothing_*.png"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  // A pair without a chessboard (a plain grey image).
  ASSERT_EQ(render("--dir " + (dir / "ok").string() + " --count 3").status, 0);
  std::filesystem::copy_file(dir / "ok" / "left_000.png", dir / "ok" / "left_003.png");
  r = run_program(DIFFBOT_CALIBRATE_CLI, "--dir " + (dir / "ok").string() + out, true);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("lacks its right image"), std::string::npos) << r.out;
  // No corners: a pair whose left image is the right one of another size.
  std::filesystem::remove(dir / "ok" / "left_003.png");
  std::filesystem::copy_file(dir / "ok" / "right_000.png", dir / "ok" / "left_003.png");
  std::filesystem::copy_file(dir / "ok" / "right_000.png", dir / "ok" / "right_003.png");
  r = calibrate("--dir " + (dir / "ok").string() + " --board 7x5" + out, true);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("no 7x5 chessboard in the left image of"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("left_000.png"), std::string::npos) << r.out;
  // Bad board spec, no input.
  EXPECT_EQ(calibrate("--dir " + (dir / "ok").string() + " --board 9by6" + out).status, 2);
  EXPECT_EQ(calibrate(out).status, 2);
  // The node with a missing or bad calibration file.
  r = run_program(DIFFBOT_VISION_SIM_CLI,
                  "--desired-render 3.8,-0.8,0 --render 0,0,0 --calibration " + (dir / "none.yaml").string(),
                  true);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("none.yaml"), std::string::npos) << r.out;
  std::filesystem::remove_all(dir);
}

TEST(CalibrateCli, SizeMismatchIsBadInput) {
  const auto dir = temp_dir("sizes");
  ASSERT_EQ(render("--dir " + dir.string() + " --count 3").status, 0);
  // A fourth pair of another size (the tool checks sizes before corners).
  diffbot::vision::Image small(32, 24);
  small.fill(128, 128, 128);
  diffbot::vision::write_png((dir / "left_003.png").string(), small);
  diffbot::vision::write_png((dir / "right_003.png").string(), small);
  const Result r = calibrate("--dir " + dir.string() + " --out " + (dir / "x.yaml").string(), true);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("size mismatch"), std::string::npos) << r.out;
  std::filesystem::remove_all(dir);
}

}  // namespace
