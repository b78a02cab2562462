#include "diffbot/vision/v4l2_capture.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <utility>

namespace diffbot::vision {

int xioctl(int fd, unsigned long request, void* arg) {
  int r = 0;
  do {
    r = ::ioctl(fd, request, arg);
  } while (r == -1 && errno == EINTR);
  return r;
}

namespace {

std::uint32_t fourcc(PixelFormat f) {
  return f == PixelFormat::kYuyv ? V4L2_PIX_FMT_YUYV : V4L2_PIX_FMT_MJPEG;
}

std::string fourcc_name(std::uint32_t f) {
  // Bit 31 marks the big-endian variant of a format (V4L2's v4l2_fourcc_be).
  const bool big_endian = (f & (1U << 31)) != 0;
  f &= ~(1U << 31);
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const auto c = static_cast<char>((f >> (8 * i)) & 0xFFU);
    s += (c >= 0x20 && c < 0x7F) ? c : '?';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return big_endian ? s + "-BE" : s;
}

std::string errno_text(int e) {
  if (e == EBUSY) return "busy (another program is using it)";
  if (e == ENOENT) return "no such device";
  if (e == EACCES) return "permission denied";
  return std::strerror(e);
}

}  // namespace

const char* to_string(PixelFormat f) { return f == PixelFormat::kYuyv ? "yuyv" : "mjpeg"; }

V4l2Capture::V4l2Capture(std::string path, const CaptureSettings& settings) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) fail(errno_text(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISCHR(st.st_mode)) fail("not a video device (not a character device)");
  v4l2_capability cap{};
  if (xioctl(fd_, VIDIOC_QUERYCAP, &cap) != 0) fail("not a V4L2 device (VIDIOC_QUERYCAP failed)");
  const std::uint32_t caps =
      (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? cap.device_caps : cap.capabilities;
  format_.card = reinterpret_cast<const char*>(cap.card);
  if ((caps & V4L2_CAP_VIDEO_CAPTURE) == 0) {
    fail(std::string("not a video capture device ('") + format_.card + "'" +
         ((caps & V4L2_CAP_VIDEO_OUTPUT) != 0 ? ", a video output" : "") + ")");
  }
  if ((caps & V4L2_CAP_STREAMING) == 0) fail("no streaming I/O (V4L2_CAP_STREAMING)");
  set_format(settings);
  set_frame_rate(settings.fps);
  fix_controls(settings.exposure);
  start_streaming(settings.buffers);
}

V4l2Capture::V4l2Capture(V4l2Capture&& other) noexcept
    : path_(std::move(other.path_)),
      fd_(std::exchange(other.fd_, -1)),
      streaming_(std::exchange(other.streaming_, false)),
      buffers_(std::move(other.buffers_)),
      format_(std::move(other.format_)) {
  other.buffers_.clear();
}

V4l2Capture::~V4l2Capture() {
  if (fd_ < 0) return;
  if (streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    (void)xioctl(fd_, VIDIOC_STREAMOFF, &type);
  }
  for (const Buffer& b : buffers_) ::munmap(b.start, b.length);
  ::close(fd_);
}

void V4l2Capture::fail(const std::string& reason) const { throw CaptureError(path_ + ": " + reason); }

void V4l2Capture::set_format(const CaptureSettings& s) {
  const std::uint32_t want = fourcc(s.format);
  bool offered = false;
  std::string offers;
  v4l2_fmtdesc d{};
  d.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  for (d.index = 0; xioctl(fd_, VIDIOC_ENUM_FMT, &d) == 0; ++d.index) {
    offered = offered || d.pixelformat == want;
    if (!offers.empty()) offers += ' ';
    offers += fourcc_name(d.pixelformat);
  }
  if (!offered) fail("unsupported format " + fourcc_name(want) + " (the device offers: " + offers + ")");

  v4l2_format f{};
  f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  f.fmt.pix.width = static_cast<std::uint32_t>(s.width);
  f.fmt.pix.height = static_cast<std::uint32_t>(s.height);
  f.fmt.pix.pixelformat = want;
  f.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(fd_, VIDIOC_S_FMT, &f) != 0) fail("VIDIOC_S_FMT: " + errno_text(errno));
  if (xioctl(fd_, VIDIOC_G_FMT, &f) != 0) fail("VIDIOC_G_FMT: " + errno_text(errno));
  const auto& p = f.fmt.pix;
  // A driver adjusts what it cannot do; a silently different frame would break the pipeline's geometry.
  if (p.pixelformat != want || static_cast<int>(p.width) != s.width ||
      static_cast<int>(p.height) != s.height || (p.field != V4L2_FIELD_NONE && p.field != V4L2_FIELD_ANY)) {
    fail("unsupported format: asked for " + fourcc_name(want) + " " + std::to_string(s.width) + "x" +
         std::to_string(s.height) + " progressive, the driver gave " + fourcc_name(p.pixelformat) + " " +
         std::to_string(p.width) + "x" + std::to_string(p.height) +
         (p.field == V4L2_FIELD_NONE ? "" : " interlaced"));
  }
  if (s.format == PixelFormat::kYuyv && p.bytesperline < p.width * 2U) fail("bytesperline below 2 x width");
  format_.width = s.width;
  format_.height = s.height;
  format_.format = s.format;
  format_.bytes_per_line = p.bytesperline;
  format_.size_image = p.sizeimage;
}

void V4l2Capture::set_frame_rate(double fps) {
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (fps > 0.0 && xioctl(fd_, VIDIOC_G_PARM, &parm) == 0 &&
      (parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) != 0) {
    parm.parm.capture.timeperframe.numerator = 1000;
    parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(std::lround(fps * 1000.0));
    (void)xioctl(fd_, VIDIOC_S_PARM, &parm);
  }
  // Report what the driver runs at (a device without TIMEPERFRAME keeps its own rate, e.g. an HDMI input).
  if (xioctl(fd_, VIDIOC_G_PARM, &parm) == 0 && parm.parm.capture.timeperframe.numerator != 0) {
    format_.fps = static_cast<double>(parm.parm.capture.timeperframe.denominator) /
                  static_cast<double>(parm.parm.capture.timeperframe.numerator);
  }
}

void V4l2Capture::fix_controls(int exposure) {
  // Auto exposure, auto white balance and auto gain change the target's colour from frame to frame, which the
  // HSV mask learnt once cannot follow: fix them where the device has them.
  const auto set = [&](std::uint32_t id, std::int32_t value, const char* name, const char* shown) {
    v4l2_queryctrl q{};
    q.id = id;
    if (xioctl(fd_, VIDIOC_QUERYCTRL, &q) != 0 || (q.flags & V4L2_CTRL_FLAG_DISABLED) != 0) {
      format_.controls.push_back(std::string(name) + ": no control");
      return;
    }
    v4l2_control c{};
    c.id = id;
    c.value = value;
    if (xioctl(fd_, VIDIOC_S_CTRL, &c) != 0) {
      format_.controls.push_back(std::string(name) + ": not set (" + std::strerror(errno) + ")");
      return;
    }
    format_.controls.push_back(std::string(name) + "=" + shown);
  };
  set(V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_MANUAL, "exposure_auto", "manual");
  set(V4L2_CID_AUTO_WHITE_BALANCE, 0, "white_balance_automatic", "off");
  set(V4L2_CID_AUTOGAIN, 0, "gain_automatic", "off");  // a gain that follows the scene moves V as well
  if (exposure >= 0) {
    set(V4L2_CID_EXPOSURE_ABSOLUTE, exposure, "exposure_time_absolute", std::to_string(exposure).c_str());
  }
}

void V4l2Capture::start_streaming(int buffers) {
  v4l2_requestbuffers req{};
  req.count = static_cast<std::uint32_t>(buffers);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_REQBUFS, &req) != 0) fail("VIDIOC_REQBUFS: " + errno_text(errno));
  if (req.count < 2) fail("the driver gave " + std::to_string(req.count) + " buffer(s), at least 2 needed");
  for (std::uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (xioctl(fd_, VIDIOC_QUERYBUF, &b) != 0) fail("VIDIOC_QUERYBUF: " + errno_text(errno));
    void* p = ::mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, b.m.offset);
    if (p == MAP_FAILED) fail(std::string("mmap: ") + std::strerror(errno));
    buffers_.push_back({p, b.length});
    if (i == 0) {
      const std::uint32_t ts = b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK;
      format_.timestamp_source = ts == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC ? "monotonic"
                                 : ts == V4L2_BUF_FLAG_TIMESTAMP_COPY    ? "copy"
                                                                         : "unknown";
    }
  }
  for (std::uint32_t i = 0; i < req.count; ++i) requeue(static_cast<int>(i));
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_STREAMON, &type) != 0) fail("VIDIOC_STREAMON: " + errno_text(errno));
  streaming_ = true;
}

bool V4l2Capture::dequeue(int timeout_ms, CapturedFrame& frame) {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r < 0 && errno == EINTR) return false;
  if (r < 0) throw std::runtime_error(path_ + ": poll: " + std::strerror(errno));
  if (r == 0) return false;
  v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_DQBUF, &b) != 0) {
    if (errno == EAGAIN) return false;
    throw std::runtime_error(path_ + ": VIDIOC_DQBUF: " + std::strerror(errno));
  }
  frame.index = static_cast<int>(b.index);
  frame.data = static_cast<const std::uint8_t*>(buffers_[b.index].start);
  frame.bytes = b.bytesused;
  frame.t_us = static_cast<std::uint64_t>(b.timestamp.tv_sec) * 1000000U +
               static_cast<std::uint64_t>(b.timestamp.tv_usec);
  frame.sequence = b.sequence;
  frame.error = (b.flags & V4L2_BUF_FLAG_ERROR) != 0;
  return true;
}

void V4l2Capture::requeue(int index) {
  v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  b.index = static_cast<std::uint32_t>(index);
  if (xioctl(fd_, VIDIOC_QBUF, &b) != 0) fail("VIDIOC_QBUF: " + errno_text(errno));
}

}  // namespace diffbot::vision
