#include "diffbot/vision/mjpeg.hpp"

#include <turbojpeg.h>

#include <stdexcept>

namespace diffbot::vision {

MjpegDecoder::MjpegDecoder() : handle_(tjInitDecompress()) {
  if (!handle_) throw std::runtime_error(std::string("tjInitDecompress: ") + tjGetErrorStr());
}

MjpegDecoder::~MjpegDecoder() { tjDestroy(handle_); }

std::string MjpegDecoder::decode(const std::uint8_t* data, std::size_t bytes, Image& out, int width,
                                 int height) {
  int w = 0, h = 0, subsampling = 0, colourspace = 0;
  // TurboJPEG's API takes non-const buffers but does not write to them.
  auto* src = const_cast<unsigned char*>(data);
  const auto size = static_cast<unsigned long>(bytes);
  if (tjDecompressHeader3(handle_, src, size, &w, &h, &subsampling, &colourspace) != 0)
    return std::string("not a JPEG frame: ") + tjGetErrorStr2(handle_);
  if ((width != 0 && w != width) || (height != 0 && h != height)) {
    return "JPEG frame is " + std::to_string(w) + "x" + std::to_string(h) + ", expected " +
           std::to_string(width) + "x" + std::to_string(height);
  }
  out.resize(w, h);
  if (tjDecompress2(handle_, src, size, out.data.data(), w, 0, h, TJPF_RGB, TJFLAG_ACCURATEDCT) != 0) {
    // A warning (e.g. trailing bytes after EOI, common with webcams) still leaves a whole image.
    if (tjGetErrorCode(handle_) != TJERR_WARNING)
      return std::string("JPEG decode failed: ") + tjGetErrorStr2(handle_);
  }
  return {};
}

std::vector<std::uint8_t> encode_jpeg(const Image& in, int quality) {
  tjhandle h = tjInitCompress();
  if (!h) throw std::runtime_error(std::string("tjInitCompress: ") + tjGetErrorStr());
  unsigned char* jpeg = nullptr;
  unsigned long size = 0;
  const int rc = tjCompress2(h, in.data.data(), in.width, 0, in.height, TJPF_RGB, &jpeg, &size, TJSAMP_422,
                             quality, TJFLAG_ACCURATEDCT);
  std::vector<std::uint8_t> out;
  if (rc == 0) out.assign(jpeg, jpeg + size);
  const std::string err = rc == 0 ? std::string() : tjGetErrorStr2(h);
  tjFree(jpeg);
  tjDestroy(h);
  if (rc != 0) throw std::runtime_error("tjCompress2: " + err);
  return out;
}

}  // namespace diffbot::vision
