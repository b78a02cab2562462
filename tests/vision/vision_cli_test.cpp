// Runs the diffbot-vision executable (path from the build) and checks its output and exit status.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

struct Result {
  int status = -1;
  std::string out;
};

/// `stderr` "2>&1" keeps the error lines in `out`.
Result run(const std::string& args, const char* stderr_to = "2>/dev/null") {
  const std::string cmd = std::string(DIFFBOT_VISION_CLI) + " " + args + " " + stderr_to;
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::filesystem::path temp_dir(const char* name) {
  auto d =
      std::filesystem::temp_directory_path() / ("diffbot_vision_cli_" + std::to_string(::getpid()) + name);
  std::filesystem::remove_all(d);
  return d;
}

TEST(VisionCli, PaperScenarioStartGivesAReference) {
  const Result r = run("--desired-render 3.8,-0.8,0 --render 0,0,0");
  EXPECT_EQ(r.status, 0);
  // x = -3.8 and y = +0.8 to within a centimetre
  double x = 0, y = 0;
  ASSERT_EQ(std::sscanf(r.out.c_str(), "frame 0 t=0.000 ok x=%lf y=%lf", &x, &y), 2) << r.out;
  EXPECT_NEAR(x, -3.8, 0.01);
  EXPECT_NEAR(y, 0.8, 0.01);
  EXPECT_NE(r.out.find("v_r=+0.2000 omega_r=-0.6000"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("references sent 1"), std::string::npos) << r.out;
}

TEST(VisionCli, RenderedFramesSavedAndReadBackGiveTheSameJson) {
  const auto dir = temp_dir("frames");
  const Result a =
      run("--desired-render 3.8,-0.8,0 --render 0,0,0 --render 2,-0.6,-0.3 --noise 0 --json --save-dir " +
          dir.string());
  ASSERT_EQ(a.status, 0);
  const Result b = run("--desired-render 3.8,-0.8,0 --noise 0 --json --dir " + dir.string());
  ASSERT_EQ(b.status, 0);
  std::istringstream sa(a.out), sb(b.out);
  std::string la, lb;
  int lines = 0;
  while (std::getline(sa, la) && std::getline(sb, lb)) {
    const auto ja = nlohmann::json::parse(la), jb = nlohmann::json::parse(lb);
    EXPECT_EQ(ja["pose"], jb["pose"]);
    EXPECT_EQ(ja["omega_r"], jb["omega_r"]);
    ++lines;
  }
  EXPECT_EQ(lines, 2);
  std::filesystem::remove_all(dir);
}

TEST(VisionCli, OneFileOfAPairMissingInADirIsBadInput) {
  const auto dir = temp_dir("orphan");
  ASSERT_EQ(run("--desired-render 3.8,-0.8,0 --render 0,0,0 --save-dir " + dir.string()).status, 0);
  std::filesystem::remove(dir / "right_000000.png");
  const Result r = run("--desired-render 3.8,-0.8,0 --dir " + dir.string());
  EXPECT_EQ(r.status, 2);
  std::filesystem::remove_all(dir);
}

TEST(VisionCli, BadUsageAndBadInputExitWith2) {
  EXPECT_EQ(run("--render 0,0,0").status, 2);                              // no desired pair
  EXPECT_EQ(run("--desired-render 3.8,-0.8 --render 0,0,0").status, 2);    // two numbers
  EXPECT_EQ(run("--desired-render 3.8,-0.8,x --render 0,0,0").status, 2);  // not a number
  EXPECT_EQ(run("--desired-render 3.8,-0.8,0").status, 2);                 // no frames
  EXPECT_EQ(run("--desired-render 3.8,-0.8,0 --left /no/such.png --right /no/such2.png").status, 2);
  EXPECT_EQ(run("--desired-render 0,0,3.14 --render 0,0,0").status, 2);  // desired pair sees no target
  EXPECT_EQ(run("--no-such-option").status, 2);
  EXPECT_EQ(run("--help").status, 0);
}

TEST(VisionCli, FrameWithoutEstimateIsReportedAndNotSent) {
  const Result r = run("--desired-render 3.8,-0.8,0 --render 0,0,1.5");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("no-estimate reason=no_target"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("references sent 0"), std::string::npos) << r.out;
}

}  // namespace

namespace {

// stdout and stderr together, for the one-line device errors.
Result run_all(const std::string& args) { return run(args, "2>&1"); }

int line_count(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

TEST(VisionCliCapture, MissingCameraIsOneLineNamingItAndExit2) {
  const Result r =
      run_all("--desired-render 3.8,-0.8,0 --left /dev/diffbot-no-video0 --right /dev/diffbot-no-video1");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "diffbot-vision: /dev/diffbot-no-video0: no such device\n");
}

TEST(VisionCliCapture, ACharacterDeviceThatIsNotV4l2IsRefused) {
  const Result r = run_all("--desired-render 3.8,-0.8,0 --stereo /dev/null");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(line_count(r.out), 1) << r.out;
  EXPECT_NE(r.out.find("/dev/null: not a V4L2 device"), std::string::npos) << r.out;
}

TEST(VisionCliCapture, ARegularFileUnderDevIsNotAVideoDevice) {
  if (!std::filesystem::is_directory("/dev/shm")) GTEST_SKIP() << "no /dev/shm";
  const std::string file = "/dev/shm/diffbot_vision_cli_" + std::to_string(::getpid());
  std::FILE* f = std::fopen(file.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fclose(f);
  const Result r = run_all("--desired-render 3.8,-0.8,0 --left " + file + " --right " + file);
  std::filesystem::remove(file);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "diffbot-vision: " + file + ": not a video device (not a character device)\n");
}

TEST(VisionCliCapture, ADeviceAndAFileDoNotMakeAPair) {
  const Result r = run_all("--desired-render 3.8,-0.8,0 --left /dev/video0 --right right.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("two /dev/ devices or two PNG files"), std::string::npos) << r.out;
}

TEST(VisionCliCapture, StereoExcludesTheOtherSourcesAndFormatIsChecked) {
  EXPECT_EQ(run("--desired-render 3.8,-0.8,0 --stereo /dev/video0 --render 0,0,0").status, 2);
  EXPECT_EQ(run("--desired-render 3.8,-0.8,0 --stereo /dev/video0 --format rgb3").status, 2);
  EXPECT_EQ(run("--desired-render 3.8,-0.8,0 --stereo /dev/video0 --max-skew 0").status, 2);
}

}  // namespace
