#include "diffbot/vision/live_capture.hpp"

#include <poll.h>

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "diffbot/vision/side_by_side.hpp"
#include "diffbot/vision/yuyv.hpp"

namespace diffbot::vision {

LiveCapture::LiveCapture(const LiveCaptureConfig& config)
    : config_(config), pairer_(static_cast<std::uint64_t>(config.max_skew_ms * 1000.0)) {
  if (!config.stereo.empty()) {
    CaptureSettings s = config.settings;
    s.width *= 2;
    devices_.emplace_back(config.stereo, s);
  } else {
    devices_.emplace_back(config.left, config.settings);
    devices_.emplace_back(config.right, config.settings);
  }
  for (const V4l2Capture& d : devices_) {
    StreamStats s;
    s.path = d.path();
    stats_.push_back(s);
    pending_.emplace_back(d.buffer_count());
    decoders_.push_back(config.settings.format == PixelFormat::kMjpeg ? std::make_unique<MjpegDecoder>()
                                                                      : nullptr);
  }
}

bool LiveCapture::take(std::size_t device, CapturedFrame& frame) {
  if (!devices_[device].dequeue(0, frame)) return false;
  StreamStats& s = stats_[device];
  if (s.frames > 0) {
    if (frame.sequence > s.last_sequence + 1) s.dropped += frame.sequence - s.last_sequence - 1;
    if (frame.t_us <= s.last_us) {
      ++s.regressions;
    } else {
      const std::uint64_t dt = frame.t_us - s.last_us;
      if (s.frames == 1 || dt < s.min_interval_us) s.min_interval_us = dt;
      if (dt > s.max_interval_us) s.max_interval_us = dt;
    }
  } else {
    s.first_us = frame.t_us;
  }
  ++s.frames;
  s.last_us = frame.t_us;
  s.last_sequence = frame.sequence;
  if (frame.error) {
    ++s.corrupt;
    devices_[device].requeue(frame.index);
    return false;
  }
  return true;
}

bool LiveCapture::convert(std::size_t device, const CapturedFrame& frame, Image& out) {
  const NegotiatedFormat& f = devices_[device].format();
  if (f.format == PixelFormat::kYuyv) {
    if (frame.bytes <
        f.bytes_per_line * static_cast<std::size_t>(f.height - 1) + static_cast<std::size_t>(f.width) * 2) {
      ++stats_[device].corrupt;
      return false;
    }
    yuyv_to_rgb(frame.data, f.width, f.height, f.bytes_per_line, out);
    return true;
  }
  if (!decoders_[device]->decode(frame.data, frame.bytes, out, f.width, f.height).empty()) {
    ++stats_[device].corrupt;
    return false;
  }
  return true;
}

bool LiveCapture::next(Image& left, Image& right, std::uint64_t& t_us, int timeout_ms) {
  std::vector<pollfd> fds;
  for (const V4l2Capture& d : devices_) fds.push_back({d.fd(), POLLIN, 0});
  // The limit holds for a pair, not for a frame: two cameras whose frames never come within max_skew of each
  // other time out too.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    const auto left_ms =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now())
            .count();
    if (left_ms <= 0) return false;
    const int r = ::poll(fds.data(), fds.size(), static_cast<int>(left_ms));
    if (r <= 0) return false;
    for (std::size_t i = 0; i < devices_.size(); ++i) {
      if ((fds[i].revents & (POLLIN | POLLERR)) == 0) continue;
      CapturedFrame frame;
      if (!take(i, frame)) continue;
      if (devices_.size() == 1) {  // side by side: one buffer holds both eyes
        const bool ok = convert(0, frame, frame_);
        devices_[0].requeue(frame.index);
        if (!ok) continue;
        split_side_by_side(frame_, left, right);
        t_us = frame.t_us;
        ++pairs_;
        return true;
      }
      pending_[i][static_cast<std::size_t>(frame.index)] = frame;
      const PairerOutcome out = pairer_.offer(static_cast<Side>(i), {frame.t_us, frame.index});
      for (const auto& rel : out.released) {
        if (rel) devices_[static_cast<std::size_t>(rel->side)].requeue(rel->frame.handle);
      }
      if (!out.paired()) continue;
      const CapturedFrame& l = pending_[0][static_cast<std::size_t>(out.left->handle)];
      const CapturedFrame& rf = pending_[1][static_cast<std::size_t>(out.right->handle)];
      const bool ok = convert(0, l, left) && convert(1, rf, right);
      devices_[0].requeue(l.index);
      devices_[1].requeue(rf.index);
      if (!ok) continue;
      t_us = l.t_us;
      ++pairs_;
      return true;
    }
  }
}

std::vector<std::string> LiveCapture::describe() const {
  std::vector<std::string> lines;
  for (const V4l2Capture& d : devices_) {
    const NegotiatedFormat& f = d.format();
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s: '%s' %s %dx%d, %.3g frames/s, time stamps %s", d.path().c_str(),
                  f.card.c_str(), to_string(f.format), f.width, f.height, f.fps, f.timestamp_source.c_str());
    std::string line = buf;
    for (const std::string& c : f.controls) line += ", " + c;
    lines.push_back(line);
  }
  return lines;
}

namespace {

double ms(std::uint64_t us) { return static_cast<double>(us) * 1e-3; }

}  // namespace

std::string LiveCapture::summary_text() const {
  std::size_t dropped = 0;
  for (const StreamStats& s : stats_) dropped += s.dropped;
  std::string out = "capture: pairs " + std::to_string(pairs_) + ", unpaired " + std::to_string(unpaired()) +
                    ", dropped " + std::to_string(dropped);
  for (std::size_t i = 0; i < stats_.size(); ++i) {
    const StreamStats& s = stats_[i];
    const NegotiatedFormat& f = devices_[i].format();
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "; %s %s %dx%d: frames %zu, dropped %zu, corrupt %zu, time stamps %.1f ms span, interval "
                  "%.1f..%.1f ms, not increasing %zu",
                  s.path.c_str(), to_string(f.format), f.width, f.height, s.frames, s.dropped, s.corrupt,
                  ms(s.last_us - s.first_us), ms(s.min_interval_us), ms(s.max_interval_us), s.regressions);
    out += buf;
  }
  return out;
}

std::string LiveCapture::summary_json() const {
  nlohmann::json j;
  j["pairs"] = pairs_;
  j["unpaired"] = unpaired();
  j["max_skew_ms"] = config_.max_skew_ms;
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < stats_.size(); ++i) {
    const StreamStats& s = stats_[i];
    const NegotiatedFormat& f = devices_[i].format();
    dropped += s.dropped;
    j["devices"].push_back({{"path", s.path},
                            {"card", f.card},
                            {"format", to_string(f.format)},
                            {"width", f.width},
                            {"height", f.height},
                            {"fps", f.fps},
                            {"timestamps", f.timestamp_source},
                            {"controls", f.controls},
                            {"frames", s.frames},
                            {"dropped", s.dropped},
                            {"corrupt", s.corrupt},
                            {"not_increasing", s.regressions},
                            {"first_us", s.first_us},
                            {"last_us", s.last_us},
                            {"min_interval_ms", ms(s.min_interval_us)},
                            {"max_interval_ms", ms(s.max_interval_us)}});
  }
  j["dropped"] = dropped;
  return nlohmann::json{{"capture", j}}.dump();
}

}  // namespace diffbot::vision
