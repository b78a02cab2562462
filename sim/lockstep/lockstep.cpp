#include "lockstep/lockstep.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "diffbot/hal/linux_clock.hpp"

namespace diffbot::tools {

LockstepFollowerBus::LockstepFollowerBus(hal::SocketCanBus& bus, const protocol::NodeIds& ids,
                                         std::uint64_t step_us, bool deliver_truth)
    : bus_(bus),
      ids_(ids),
      step_us_(step_us),
      truth_id_(protocol::frame_id(protocol::MessageKind::kSimTruthPose, ids)),
      deliver_truth_(deliver_truth) {
  (void)e2e_.configure(protocol::E2eConfig{4});
  const hal::CanFilter all{0, 0};
  (void)bus_.set_filters(&all, 1);
}

bool LockstepFollowerBus::wait_step(const std::atomic<bool>& stop) {
  hal::CanRxFrame rx;
  while (!stop.load()) {
    if (!bus_.receive(rx)) {
      (void)bus_.wait_readable(100);
      continue;
    }
    if (rx.frame.id != truth_id_ || rx.frame.flags != hal::kCanFlagNone) {
      arriving_.push_back(rx);
      continue;
    }
    protocol::SimTruthPose m;
    std::uint8_t counter = 0;
    const protocol::DecodeStatus st = protocol::decode(rx.frame, ids_, m, counter);
    const protocol::E2eStatus e = e2e_.on_frame(counter, protocol::passed_crc(st));
    if (st != protocol::DecodeStatus::kOk || !protocol::e2e_usable(e)) continue;
    if (deliver_truth_) arriving_.push_back(rx);
    if (steps_ > 0) now_us_ += step_us_;
    ++steps_;
    pose_ = Eigen::Vector3d(m.x, m.y, m.theta);
    counter_ = counter;
    // Everything that arrived since the previous step is input of this one.
    for (hal::CanRxFrame& f : arriving_) {
      f.timestamp_us = now_us_;
      pending_.push_back(f);
    }
    arriving_.clear();
    return true;
  }
  return false;
}

bool LockstepFollowerBus::receive(hal::CanRxFrame& rx) {
  if (pending_.empty()) return false;
  rx = pending_.front();
  pending_.pop_front();
  return true;
}

bool LockstepFollowerBus::set_filters(const hal::CanFilter* filters, std::size_t count) {
  if (count + 1 > hal::kMaxCanFilters || (filters == nullptr && count > 0)) return false;
  std::vector<hal::CanFilter> all(filters, filters + count);
  all.push_back({truth_id_, hal::kCanStandardIdMask});
  return bus_.set_filters(all.data(), all.size());
}

LockstepAckWriter::LockstepAckWriter(const std::string& path) {
  // Read-write: opening never fails for want of a reader (the emulator may open its end later); this
  // process never reads, so the acknowledgements still go to the emulator.
  fd_ = ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) error_ = "cannot open lock-step FIFO '" + path + "' for writing: " + std::strerror(errno);
}

LockstepAckWriter::~LockstepAckWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void LockstepAckWriter::ack(std::uint8_t counter) {
  if (fd_ >= 0) (void)!::write(fd_, &counter, 1);
}

LockstepAckReader::LockstepAckReader(const std::string& path) {
  if (::mkfifo(path.c_str(), 0600) != 0 && errno != EEXIST) {
    error_ = "cannot create lock-step FIFO '" + path + "': " + std::strerror(errno);
    return;
  }
  // Read-write: the FIFO never reports end-of-file while vision processes come and go.
  fd_ = ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) error_ = "cannot open lock-step FIFO '" + path + "': " + std::strerror(errno);
}

LockstepAckReader::~LockstepAckReader() {
  if (fd_ >= 0) ::close(fd_);
}

bool LockstepAckReader::wait(std::uint8_t counter, int silence_ms, bool present) {
  if (fd_ < 0) return false;
  const auto silence_us = static_cast<std::uint64_t>(silence_ms) * 1000u;
  std::uint64_t deadline = hal::LinuxMonotonicClock{}.now_us() + (present ? silence_us : 0);
  for (;;) {
    std::uint8_t buf[64];
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n > 0) {
      for (ssize_t i = 0; i < n; ++i) {
        if (buf[i] == counter) return true;
      }
      // The writer is alive (acknowledging earlier steps): give it the full silence again.
      deadline = hal::LinuxMonotonicClock{}.now_us() + silence_us;
      continue;
    }
    const std::uint64_t now = hal::LinuxMonotonicClock{}.now_us();
    if (now >= deadline) return false;
    pollfd p{fd_, POLLIN, 0};
    (void)::poll(&p, 1, static_cast<int>((deadline - now + 999) / 1000));
  }
}

}  // namespace diffbot::tools
