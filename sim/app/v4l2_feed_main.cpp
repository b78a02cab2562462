// diffbot-v4l2-feed: writes a stereo pair, rendered or read from PNG files, as YUYV into V4L2 video output
// devices, over and over, until --duration or SIGINT/SIGTERM. With --vivid-loop it first wires vivid's
// loop-back (docs/vision.md, "Live capture"): the capture device gets the output's DV timings and its
// "Loop Video" control on, so what goes out comes back on the capture node, as from a camera.
//
//   diffbot-v4l2-feed --output /dev/video1 --output /dev/video3 --vivid-loop /dev/video0
//       --vivid-loop /dev/video2 --render 1.8,-0.4,0 --duration 60
//   diffbot-v4l2-feed --output /dev/video1 --side-by-side --left l.png --right r.png
//
// Exit status: 0 done, 2 bad usage or a device that cannot serve (one line naming it), 1 other errors.

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "camera/stereo_camera.hpp"
#include "diffbot/hal/stop_signal.hpp"
#include "diffbot/vision/png_io.hpp"
#include "diffbot/vision/side_by_side.hpp"
#include "diffbot/vision/v4l2_capture.hpp"
#include "diffbot/vision/yuyv.hpp"

namespace {

using diffbot::vision::CaptureError;
using diffbot::vision::Image;

using diffbot::vision::xioctl;

class Fd {
 public:
  explicit Fd(const std::string& path)
      : path_(path), fd_(::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC)) {
    if (fd_ < 0) fail(std::strerror(errno));
  }
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  [[nodiscard]] int get() const { return fd_; }
  [[noreturn]] void fail(const std::string& why) const { throw CaptureError(path_ + ": " + why); }
  void ioctl_or_fail(unsigned long request, void* arg, const char* name) const {
    if (xioctl(fd_, request, arg) != 0) fail(std::string(name) + ": " + std::strerror(errno));
  }

 private:
  std::string path_;
  int fd_;
};

/// The first DV timings preset of `fd`'s current input or output that is width x height, progressive.
v4l2_dv_timings find_timings(const Fd& fd, unsigned long enum_request, int width, int height) {
  v4l2_enum_dv_timings e{};
  for (e.index = 0; xioctl(fd.get(), enum_request, &e) == 0; ++e.index) {
    const v4l2_bt_timings& bt = e.timings.bt;
    if (static_cast<int>(bt.width) == width && static_cast<int>(bt.height) == height && bt.interlaced == 0)
      return e.timings;
  }
  fd.fail("no DV timings preset for " + std::to_string(width) + "x" + std::to_string(height) + "p");
}

/// Sets a control found by its name (vivid's own controls have no fixed ids in the uapi headers).
void set_named_control(const Fd& fd, const char* name, std::int32_t value) {
  v4l2_queryctrl q{};
  q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
  while (xioctl(fd.get(), VIDIOC_QUERYCTRL, &q) == 0) {
    if (std::strcmp(reinterpret_cast<const char*>(q.name), name) == 0) {
      v4l2_ext_control c{};
      c.id = q.id;
      c.value = value;
      v4l2_ext_controls cs{};
      cs.which = V4L2_CTRL_WHICH_CUR_VAL;
      cs.count = 1;
      cs.controls = &c;
      fd.ioctl_or_fail(VIDIOC_S_EXT_CTRLS, &cs, name);
      return;
    }
    q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
  }
  fd.fail(std::string("no control '") + name + "'");
}

/// Capture side of vivid's loop: input 0 (an HDMI input), the output's timings, looping on, no OSD text
/// over the picture.
void wire_vivid_loop(const std::string& capture, const v4l2_dv_timings& timings) {
  const Fd fd(capture);
  int input = 0;
  fd.ioctl_or_fail(VIDIOC_S_INPUT, &input, "VIDIOC_S_INPUT");
  v4l2_dv_timings t = timings;
  fd.ioctl_or_fail(VIDIOC_S_DV_TIMINGS, &t, "VIDIOC_S_DV_TIMINGS (is input 0 an HDMI input?)");
  set_named_control(fd, "Loop Video", 1);
  set_named_control(fd, "OSD Text Mode", 2);  // "None"
}

/// One video output streaming the same YUYV picture from mmap buffers.
class OutputStream {
 public:
  OutputStream(const std::string& path, const Image& picture) : fd_(path) {
    v4l2_capability cap{};
    fd_.ioctl_or_fail(VIDIOC_QUERYCAP, &cap, "VIDIOC_QUERYCAP");
    const std::uint32_t caps =
        (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? cap.device_caps : cap.capabilities;
    if ((caps & V4L2_CAP_VIDEO_OUTPUT) == 0 || (caps & V4L2_CAP_STREAMING) == 0)
      fd_.fail("not a streaming video output device");
    int output = 0;
    fd_.ioctl_or_fail(VIDIOC_S_OUTPUT, &output, "VIDIOC_S_OUTPUT");
    timings_ = find_timings(fd_, VIDIOC_ENUM_DV_TIMINGS, picture.width, picture.height);
    fd_.ioctl_or_fail(VIDIOC_S_DV_TIMINGS, &timings_, "VIDIOC_S_DV_TIMINGS");
    v4l2_format f{};
    f.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
    f.fmt.pix.width = static_cast<std::uint32_t>(picture.width);
    f.fmt.pix.height = static_cast<std::uint32_t>(picture.height);
    f.fmt.pix.pixelformat = V4L2_PIX_FMT_YUYV;
    f.fmt.pix.field = V4L2_FIELD_NONE;
    fd_.ioctl_or_fail(VIDIOC_S_FMT, &f, "VIDIOC_S_FMT");
    if (static_cast<int>(f.fmt.pix.width) != picture.width ||
        static_cast<int>(f.fmt.pix.height) != picture.height || f.fmt.pix.pixelformat != V4L2_PIX_FMT_YUYV) {
      fd_.fail("the driver would not take YUYV " + std::to_string(picture.width) + "x" +
               std::to_string(picture.height));
    }
    std::vector<std::uint8_t> packed(static_cast<std::size_t>(picture.width) * 2U *
                                     static_cast<std::size_t>(picture.height));
    diffbot::vision::rgb_to_yuyv(picture, packed.data());
    v4l2_requestbuffers req{};
    req.count = 4;
    req.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
    req.memory = V4L2_MEMORY_MMAP;
    fd_.ioctl_or_fail(VIDIOC_REQBUFS, &req, "VIDIOC_REQBUFS");
    for (std::uint32_t i = 0; i < req.count; ++i) {
      v4l2_buffer b{};
      b.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
      b.memory = V4L2_MEMORY_MMAP;
      b.index = i;
      fd_.ioctl_or_fail(VIDIOC_QUERYBUF, &b, "VIDIOC_QUERYBUF");
      void* p = ::mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_.get(), b.m.offset);
      if (p == MAP_FAILED) fd_.fail(std::string("mmap: ") + std::strerror(errno));
      maps_.push_back({p, b.length});
      auto* dst = static_cast<std::uint8_t*>(p);
      const std::size_t row = static_cast<std::size_t>(picture.width) * 2U;
      for (int y = 0; y < picture.height; ++y)
        std::memcpy(dst + static_cast<std::size_t>(y) * f.fmt.pix.bytesperline, packed.data() + y * row, row);
      bytes_ = f.fmt.pix.sizeimage;
      queue(i);
    }
    int type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
    fd_.ioctl_or_fail(VIDIOC_STREAMON, &type, "VIDIOC_STREAMON");
  }
  ~OutputStream() {
    int type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
    (void)xioctl(fd_.get(), VIDIOC_STREAMOFF, &type);
    for (const auto& [p, n] : maps_) ::munmap(p, n);
  }
  OutputStream(const OutputStream&) = delete;
  OutputStream& operator=(const OutputStream&) = delete;

  /// Takes back a shown buffer, if any, and queues it again with the same picture; frames written so far.
  std::size_t service() {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
    b.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_.get(), VIDIOC_DQBUF, &b) == 0) queue(b.index);
    return written_;
  }
  [[nodiscard]] int fd() const { return fd_.get(); }
  [[nodiscard]] const v4l2_dv_timings& timings() const { return timings_; }

 private:
  void queue(std::uint32_t index) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = index;
    b.bytesused = bytes_;
    b.field = V4L2_FIELD_NONE;
    fd_.ioctl_or_fail(VIDIOC_QBUF, &b, "VIDIOC_QBUF");
    ++written_;
  }
  Fd fd_;
  v4l2_dv_timings timings_{};
  std::vector<std::pair<void*, std::size_t>> maps_;
  std::uint32_t bytes_ = 0;
  std::size_t written_ = 0;
};

Eigen::Vector3d parse_pose(const std::string& text) {
  std::stringstream ss(text);
  std::vector<double> v;
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::stod(item));
  if (v.size() != 3) throw CLI::ValidationError("--render", "expected x,y,theta, got '" + text + "'");
  return {v[0], v[1], v[2]};
}

int run(int argc, char** argv) {
  CLI::App app{"diffbot V4L2 feeder: a stereo pair, as YUYV, into video output devices"};
  std::vector<std::string> outputs, loops;
  std::string left_png, right_png, render;
  bool side_by_side = false;
  double duration_s = 0.0;
  diffbot::sim::StereoCameraConfig camera;
  app.add_option("--output", outputs, "video output device: one (side by side) or two (left, right)")
      ->required();
  app.add_option("--vivid-loop", loops, "vivid capture device to loop the matching --output to (repeatable)");
  auto* o_left = app.add_option("--left", left_png, "left image (PNG)");
  auto* o_right = app.add_option("--right", right_png, "right image (PNG)");
  auto* o_render = app.add_option("--render", render, "render the pair at world pose x,y,theta");
  app.add_flag("--side-by-side", side_by_side, "one output device carrying both eyes, left eye on the left");
  app.add_option("--duration", duration_s, "stop after this long [s]; 0 runs until SIGINT/SIGTERM");
  app.add_option("--width", camera.width, "rendered image width [px]")->check(CLI::PositiveNumber);
  app.add_option("--height", camera.height, "rendered image height [px]")->check(CLI::PositiveNumber);
  app.add_option("--focal", camera.focal_px, "rendered focal length f [px]")->check(CLI::PositiveNumber);
  app.add_option("--cx", camera.cx, "rendered principal point x [px]");
  app.add_option("--cy", camera.cy, "rendered principal point y [px]");
  app.add_option("--noise", camera.noise_std, "rendered image noise, std [grey levels]");
  o_left->needs(o_right);
  o_right->needs(o_left);
  o_render->excludes(o_left);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (left_png.empty() && render.empty()) throw CLI::ValidationError("give --left/--right or --render");
  if (outputs.size() != (side_by_side ? 1U : 2U))
    throw CLI::ValidationError("--output",
                               side_by_side ? "--side-by-side takes one" : "give two (left, right)");
  if (!loops.empty() && loops.size() != outputs.size())
    throw CLI::ValidationError("--vivid-loop", "one per --output");

  Image l, r;
  if (!render.empty()) {
    diffbot::sim::StereoCamera cam(camera);
    cam.render(parse_pose(render), l, r);
  } else {
    l = diffbot::vision::read_png(left_png);
    r = diffbot::vision::read_png(right_png);
  }
  std::vector<Image> pictures;
  if (side_by_side) {
    Image both(l.width + r.width, l.height);
    for (int y = 0; y < l.height; ++y) {
      std::memcpy(both.pixel(0, y), l.pixel(0, y), static_cast<std::size_t>(l.width) * 3U);
      std::memcpy(both.pixel(l.width, y), r.pixel(0, y), static_cast<std::size_t>(r.width) * 3U);
    }
    pictures.push_back(std::move(both));
  } else {
    pictures = {l, r};
  }
  if (!diffbot::hal::install_stop_signal_handlers())
    throw std::runtime_error("cannot install signal handlers");
  std::vector<std::unique_ptr<OutputStream>> streams;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    streams.push_back(std::make_unique<OutputStream>(outputs[i], pictures[i]));
    if (!loops.empty()) wire_vivid_loop(loops[i], streams.back()->timings());
    std::cerr << "diffbot-v4l2-feed: " << outputs[i] << ": YUYV " << pictures[i].width << "x"
              << pictures[i].height << (loops.empty() ? "" : ", looped to " + loops[i]) << '\n';
  }
  const auto start = std::chrono::steady_clock::now();
  std::vector<pollfd> fds;
  for (const auto& s : streams) fds.push_back({s->fd(), POLLOUT, 0});
  while (!diffbot::hal::stop_requested()) {
    if (duration_s > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= duration_s)
      break;
    if (::poll(fds.data(), fds.size(), 200) <= 0) continue;
    for (std::size_t i = 0; i < streams.size(); ++i)
      if ((fds[i].revents & POLLOUT) != 0) (void)streams[i]->service();
  }
  for (std::size_t i = 0; i < streams.size(); ++i)
    std::cerr << "diffbot-v4l2-feed: " << outputs[i] << ": " << streams[i]->service() << " buffers queued\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const CaptureError& e) {
    std::cerr << "diffbot-v4l2-feed: " << e.what() << '\n';
    return 2;
  } catch (const CLI::ValidationError& e) {
    std::cerr << "diffbot-v4l2-feed: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "diffbot-v4l2-feed: " << e.what() << '\n';
    return 1;
  }
}
