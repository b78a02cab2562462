#pragma once
/// MJPEG frames (one JPEG per V4L2 buffer) to RGB8, through libturbojpeg.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "diffbot/vision/image.hpp"

namespace diffbot::vision {

/// Owns one TurboJPEG decompressor; not thread-safe, one per capture stream.
class MjpegDecoder {
 public:
  MjpegDecoder();
  ~MjpegDecoder();
  MjpegDecoder(const MjpegDecoder&) = delete;
  MjpegDecoder& operator=(const MjpegDecoder&) = delete;

  /// Decodes `bytes` into `out` (resized to the JPEG's size). Returns an empty string, or why it failed
  /// (corrupt data, a frame of another size than `width` x `height` when those are non-zero).
  [[nodiscard]] std::string decode(const std::uint8_t* data, std::size_t bytes, Image& out, int width = 0,
                                   int height = 0);

 private:
  void* handle_ = nullptr;
};

/// RGB8 to JPEG at `quality` (1..100), 4:2:2 subsampling as webcams send: for the tests and the feeder.
[[nodiscard]] std::vector<std::uint8_t> encode_jpeg(const Image& in, int quality);

}  // namespace diffbot::vision
