// Runs diffbot-vision (the shipped companion node) and diffbot-vision-sim (the same node on rendered pairs)
// as processes (paths from the build) and checks their output and exit status.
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
Result run_program(const char* program, const std::string& args, const char* stderr_to) {
  const std::string cmd = std::string(program) + " " + args + " " + stderr_to;
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

Result run(const std::string& args, const char* stderr_to = "2>/dev/null") {
  return run_program(DIFFBOT_VISION_CLI, args, stderr_to);
}
Result run_sim(const std::string& args, const char* stderr_to = "2>/dev/null") {
  return run_program(DIFFBOT_VISION_SIM_CLI, args, stderr_to);
}

std::filesystem::path temp_dir(const char* name) {
  auto d =
      std::filesystem::temp_directory_path() / ("diffbot_vision_cli_" + std::to_string(::getpid()) + name);
  std::filesystem::remove_all(d);
  return d;
}

TEST(VisionCli, PaperScenarioStartGivesAReference) {
  const Result r = run_sim("--desired-render 3.8,-0.8,0 --render 0,0,0");
  EXPECT_EQ(r.status, 0);
  // x = -3.8 and y = +0.8 to within a centimetre
  double x = 0, y = 0;
  ASSERT_EQ(std::sscanf(r.out.c_str(), "frame 0 t=0.000 ok x=%lf y=%lf", &x, &y), 2) << r.out;
  EXPECT_NEAR(x, -3.8, 0.01);
  EXPECT_NEAR(y, 0.8, 0.01);
  EXPECT_NE(r.out.find("v_r=+0.2000 omega_r=-0.6000"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("references sent 1"), std::string::npos) << r.out;
}

/// The desired pair of the paper's goal, rendered once into `dir` by the simulation's program.
std::string desired_pair(const std::filesystem::path& dir) {
  if (!std::filesystem::exists(dir / "desired_right.png")) {
    EXPECT_EQ(run_sim("--desired-render 3.8,-0.8,0 --render 0,0,0 --save-dir " + dir.string()).status, 0);
  }
  return "--desired-left " + (dir / "desired_left.png").string() + " --desired-right " +
         (dir / "desired_right.png").string();
}

// The shipped node replays what the simulation's rendered and saved: the same estimates and references.
TEST(VisionCli, RenderedFramesSavedAndReadBackGiveTheSameJson) {
  const auto dir = temp_dir("frames");
  const Result a =
      run_sim("--desired-render 3.8,-0.8,0 --render 0,0,0 --render 2,-0.6,-0.3 --noise 0 --json --save-dir " +
              dir.string());
  ASSERT_EQ(a.status, 0);
  const Result b = run("--desired-left " + (dir / "desired_left.png").string() + " --desired-right " +
                       (dir / "desired_right.png").string() + " --json --dir " + dir.string());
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
  const std::string desired = desired_pair(dir);
  std::filesystem::remove(dir / "right_000000.png");
  const Result r = run(desired + " --dir " + dir.string(), "2>&1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("--dir"), std::string::npos) << r.out;
  std::filesystem::remove_all(dir);
}

TEST(VisionCli, BadUsageAndBadInputExitWith2) {
  EXPECT_EQ(run_sim("--render 0,0,0").status, 2);                              // no desired pair
  EXPECT_EQ(run_sim("--desired-render 3.8,-0.8 --render 0,0,0").status, 2);    // two numbers
  EXPECT_EQ(run_sim("--desired-render 3.8,-0.8,x --render 0,0,0").status, 2);  // not a number
  EXPECT_EQ(run_sim("--desired-render 3.8,-0.8,0").status, 2);                 // no frames
  EXPECT_EQ(run_sim("--desired-render 0,0,3.14 --render 0,0,0").status, 2);    // desired pair sees no target
  EXPECT_EQ(run_sim("--no-such-option").status, 2);
  EXPECT_EQ(run_sim("--help").status, 0);
  const auto dir = temp_dir("bad");
  const std::string desired = desired_pair(dir);
  EXPECT_EQ(run(desired).status, 2);                                                 // no frames
  EXPECT_EQ(run(desired + " --left /no/such.png --right /no/such2.png").status, 2);  // missing files
  EXPECT_EQ(run("--dir " + dir.string()).status, 2);                                 // no desired pair
  EXPECT_EQ(run("--desired-left /no/such.png --desired-right /no/such2.png --dir " + dir.string()).status, 2);
  EXPECT_EQ(run("--no-such-option").status, 2);
  EXPECT_EQ(run("--help").status, 0);
  // A principal point outside the image (the default cx = 320 in a 200 px wide image), an image too large.
  for (const char* rig : {" --width 200", " --height 100", " --width 20000"}) {
    const Result shipped = run(desired + " --dir " + dir.string() + rig, "2>&1");
    EXPECT_EQ(shipped.status, 2) << rig << ": " << shipped.out;
    EXPECT_NE(shipped.out.find("diffbot-vision: camera: "), std::string::npos) << shipped.out;
    const Result sim = run_sim(std::string("--desired-render 3.8,-0.8,0 --render 0,0,0") + rig, "2>&1");
    EXPECT_EQ(sim.status, 2) << rig << ": " << sim.out;
    EXPECT_NE(sim.out.find("diffbot-vision-sim: camera: "), std::string::npos) << sim.out;
  }
  std::filesystem::remove_all(dir);
}

// The companion computer's program renders nothing: the simulation's modes are diffbot-vision-sim's.
TEST(VisionCli, TheShippedProgramHasNoSimulatedCamera) {
  const auto dir = temp_dir("shipped");
  const std::string desired = desired_pair(dir);
  for (const char* sim_only :
       {"--desired-render 3.8,-0.8,0", "--render 0,0,0", "--render-from-can", "--lockstep-fifo f",
        "--time-scale 0.5", "--noise 0", "--render-lens-example"}) {
    const Result r = run(desired + " --dir " + dir.string() + " " + sim_only, "2>&1");
    EXPECT_EQ(r.status, 2) << sim_only;
    const std::string option = std::string(sim_only).substr(0, std::string(sim_only).find(' '));
    EXPECT_NE(r.out.find(option), std::string::npos) << sim_only << ": " << r.out;
  }
  const Result help = run("--help");
  EXPECT_EQ(help.out.find("render"), std::string::npos) << help.out;
  EXPECT_EQ(help.out.find("SimTruthPose"), std::string::npos) << help.out;
  std::filesystem::remove_all(dir);
}

TEST(VisionCli, FrameWithoutEstimateIsReportedAndNotSent) {
  const Result r = run_sim("--desired-render 3.8,-0.8,0 --render 0,0,1.5");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("no-estimate reason=no_target"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("references sent 0"), std::string::npos) << r.out;
}

}  // namespace

namespace {

// stdout and stderr together, for the one-line device errors; the desired pair rendered once.
Result run_all(const std::string& args) {
  static const std::string desired = desired_pair(temp_dir("capture"));
  return run(desired + " " + args, "2>&1");
}

int line_count(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

TEST(VisionCliCapture, MissingCameraIsOneLineNamingItAndExit2) {
  const Result r = run_all("--left /dev/diffbot-no-video0 --right /dev/diffbot-no-video1");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "diffbot-vision: /dev/diffbot-no-video0: no such device\n");
}

TEST(VisionCliCapture, ACharacterDeviceThatIsNotV4l2IsRefused) {
  const Result r = run_all("--stereo /dev/null");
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
  const Result r = run_all("--left " + file + " --right " + file);
  std::filesystem::remove(file);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "diffbot-vision: " + file + ": not a video device (not a character device)\n");
}

TEST(VisionCliCapture, ADeviceAndAFileDoNotMakeAPair) {
  const Result r = run_all("--left /dev/video0 --right right.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("two /dev/ devices or two PNG files"), std::string::npos) << r.out;
}

TEST(VisionCliCapture, StereoExcludesTheOtherSourcesAndFormatIsChecked) {
  EXPECT_EQ(run_all("--stereo /dev/video0 --dir .").status, 2);
  EXPECT_EQ(run_all("--stereo /dev/video0 --format rgb3").status, 2);
  EXPECT_EQ(run_all("--stereo /dev/video0 --max-skew 0").status, 2);
}

}  // namespace
