#include "diffbot/hal/virtual_can.hpp"

#include <algorithm>
#include <cstdio>

#include "diffbot/hal/can_bit_timing.hpp"
#include "diffbot/hal/candump.hpp"

namespace diffbot::hal {

CanTxResult VirtualCanPort::send(const CanFrame& frame) {
  if (!frame_valid(frame) || (frame.flags & kCanFlagRemote)) {
    ++counters_.tx_dropped;
    return CanTxResult::kInvalid;
  }
  if (state_ == CanBusState::kBusOff) {
    ++counters_.tx_dropped;
    return CanTxResult::kBusOff;
  }
  ++counters_.tx_frames;
  bus_.transmit(*this, frame);
  return CanTxResult::kQueued;
}

bool VirtualCanPort::receive(CanRxFrame& out) {
  const std::uint64_t now = bus_.now_us();
  if (rx_count_ == 0 || rx_[0].at_us > now) return false;
  out.frame = rx_[0].frame;
  out.timestamp_us = rx_[0].at_us;
  std::move(rx_.begin() + 1, rx_.begin() + static_cast<std::ptrdiff_t>(rx_count_), rx_.begin());
  --rx_count_;
  ++counters_.rx_frames;
  return true;
}

bool VirtualCanPort::set_filters(const CanFilter* filters, std::size_t count) {
  if (count > kMaxCanFilters || (count > 0 && filters == nullptr)) return false;
  std::copy(filters, filters + count, filters_.begin());
  filter_count_ = count;
  return true;
}

void VirtualCanPort::recover() {
  if (state_ != CanBusState::kBusOff || in_bus_off_window_) return;
  state_ = CanBusState::kErrorActive;
  ++counters_.bus_off_recoveries;
}

void VirtualCanPort::deliver(const CanFrame& f, std::uint64_t at_us) {
  if (!filters_accept(filters_.data(), filter_count_, f.id)) {
    ++counters_.rx_filtered;
    return;
  }
  if (rx_count_ == kRxCapacity) {
    ++counters_.rx_overruns;
    return;
  }
  std::size_t i = rx_count_;
  while (i > 0 && rx_[i - 1].at_us > at_us) {  // stable: equal times keep send order
    rx_[i] = rx_[i - 1];
    --i;
  }
  rx_[i] = Pending{f, at_us};
  ++rx_count_;
}

VirtualCanBus::VirtualCanBus(const ManualClock& clock, const VirtualCanFaults& faults, std::uint64_t seed)
    : clock_(clock), faults_(faults), rng_(seed) {}

VirtualCanPort& VirtualCanBus::attach(const std::string& name) {
  ports_.push_back(std::unique_ptr<VirtualCanPort>(new VirtualCanPort(*this, name)));
  return *ports_.back();
}

void VirtualCanBus::inject_bus_off(const VirtualCanPort& port, std::uint64_t start_us,
                                   std::uint64_t duration_us) {
  bus_off_.push_back({&port, start_us, start_us + duration_us});
}

void VirtualCanBus::set_log(std::ostream* log, std::string iface) {
  log_ = log;
  iface_ = std::move(iface);
}

void VirtualCanBus::poll() {
  const std::uint64_t now = clock_.now_us();
  for (auto& p : ports_) {
    bool inside = false;
    for (const auto& w : bus_off_) {
      if (w.port == p.get() && now >= w.start_us && now < w.end_us) inside = true;
    }
    if (inside && p->state_ != CanBusState::kBusOff) {
      p->state_ = CanBusState::kBusOff;
      ++p->counters_.bus_off_events;
      ++p->counters_.error_frames;
    }
    p->in_bus_off_window_ = inside;
  }
}

void VirtualCanBus::transmit(const VirtualCanPort& from, CanFrame frame) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (faults_.loss > 0.0 && u(rng_) < faults_.loss) {
    ++stats_.lost;
    return;
  }
  if (faults_.corruption > 0.0 && u(rng_) < faults_.corruption && frame.dlc > 0) {
    std::uniform_int_distribution<unsigned> bit(0, 8u * frame.dlc - 1u);
    const unsigned b = bit(rng_);
    frame.data[b / 8] = static_cast<std::uint8_t>(frame.data[b / 8] ^ (1u << (b % 8)));
    ++stats_.corrupted;
    stats_.corrupted_ids.push_back(frame.id);
  }
  const std::uint64_t now = clock_.now_us();
  std::uint64_t at = now + faults_.latency_us;
  if (faults_.jitter_us > 0) at += std::uniform_int_distribution<std::uint64_t>(0, faults_.jitter_us)(rng_);
  if (faults_.reorder > 0.0 && u(rng_) < faults_.reorder) {
    at += faults_.reorder_delay_us;
    ++stats_.reordered;
  }
  const bool duplicate = faults_.duplication > 0.0 && u(rng_) < faults_.duplication;
  const int copies = duplicate ? 2 : 1;
  if (duplicate) ++stats_.duplicated;
  for (int c = 0; c < copies; ++c) {
    ++stats_.frames;
    stats_.bits += can_frame_bits(frame);
    log_frame(frame, now);
    for (auto& p : ports_) {
      if (p.get() != &from) p->deliver(frame, at + static_cast<std::uint64_t>(c) * 100u);
    }
  }
}

void VirtualCanBus::log_frame(const CanFrame& f, std::uint64_t t_us) {
  if (log_ == nullptr) return;
  *log_ << candump_line(t_us, iface_, f) << '\n';
}

double VirtualCanBus::load(double bitrate, std::uint64_t elapsed_us) const {
  if (elapsed_us == 0 || bitrate <= 0.0) return 0.0;
  return static_cast<double>(stats_.bits) / bitrate / (static_cast<double>(elapsed_us) * 1e-6);
}

}  // namespace diffbot::hal
