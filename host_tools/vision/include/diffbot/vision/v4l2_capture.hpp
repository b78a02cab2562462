#pragma once
/// One V4L2 video capture device through the kernel's ioctl interface (<linux/videodev2.h>, no libv4l):
/// capability and format checks, frame rate, fixed exposure, white balance and gain, mmap streaming, and
/// frames with the driver's time stamps and sequence numbers.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace diffbot::vision {

enum class PixelFormat { kYuyv, kMjpeg };
[[nodiscard]] const char* to_string(PixelFormat f);

/// ioctl(2), retried while a signal interrupts it (EINTR).
int xioctl(int fd, unsigned long request, void* arg);

/// A device that cannot be used as asked: missing, busy, not a capture device, unsupported format. what()
/// is one line that names the device and the reason.
struct CaptureError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct CaptureSettings {
  int width = 640;
  int height = 480;
  PixelFormat format = PixelFormat::kYuyv;
  double fps = 30.0;
  int exposure = -1;  ///< V4L2_CID_EXPOSURE_ABSOLUTE when >= 0 (100 us units); else the device's value
  int buffers = 4;
};

/// A dequeued buffer; valid until requeue(index).
struct CapturedFrame {
  const std::uint8_t* data = nullptr;
  std::size_t bytes = 0;
  std::uint64_t t_us = 0;  ///< the driver's time stamp (v4l2_buffer.timestamp)
  std::uint32_t sequence = 0;
  int index = -1;
  bool error = false;  ///< V4L2_BUF_FLAG_ERROR: the driver flagged the data as corrupt
};

/// What the device agreed to.
struct NegotiatedFormat {
  int width = 0;
  int height = 0;
  PixelFormat format = PixelFormat::kYuyv;
  std::size_t bytes_per_line = 0;
  std::size_t size_image = 0;
  double fps = 0.0;              ///< from G_PARM after S_PARM; 0 when the driver does not say
  std::string timestamp_source;  ///< "monotonic", "copy" or "unknown" (V4L2_BUF_FLAG_TIMESTAMP_*)
  std::string card;              ///< VIDIOC_QUERYCAP card name
  std::vector<std::string>
      controls;  ///< what was set, e.g. "exposure_auto=manual", "white_balance: no control"
};

/// Open, configured and streaming after construction; move-only; closing stops the stream. Not
/// thread-safe. Throws CaptureError for a device that cannot serve the settings, std::runtime_error for
/// other failures.
class V4l2Capture {
 public:
  V4l2Capture(std::string path, const CaptureSettings& settings);
  ~V4l2Capture();
  V4l2Capture(V4l2Capture&& other) noexcept;
  V4l2Capture& operator=(V4l2Capture&&) = delete;
  V4l2Capture(const V4l2Capture&) = delete;
  V4l2Capture& operator=(const V4l2Capture&) = delete;

  /// Waits up to timeout_ms for a frame (poll); false on timeout. Throws std::runtime_error on a failed
  /// dequeue.
  [[nodiscard]] bool dequeue(int timeout_ms, CapturedFrame& frame);
  /// Hands a dequeued buffer back to the driver.
  void requeue(int index);

  [[nodiscard]] const NegotiatedFormat& format() const { return format_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] int fd() const { return fd_; }
  [[nodiscard]] std::size_t buffer_count() const { return buffers_.size(); }

 private:
  [[noreturn]] void fail(const std::string& reason) const;
  void set_format(const CaptureSettings& s);
  void set_frame_rate(double fps);
  void fix_controls(int exposure);
  void start_streaming(int buffers);

  struct Buffer {
    void* start = nullptr;
    std::size_t length = 0;
  };
  std::string path_;
  int fd_ = -1;
  bool streaming_ = false;
  std::vector<Buffer> buffers_;
  NegotiatedFormat format_;
};

}  // namespace diffbot::vision
