#pragma once
/// An ideal CAN bus in one process: every frame a port sends is delivered at once to every other port whose
/// acceptance filters pass it, stamped with the bus's current time. Nothing is lost, corrupted or delayed,
/// except when a port's receive ring is full (counted as an overrun, as a real controller would). The
/// in-process simulation runs the firmware task on it, with the software plant as its drives.
///
/// Header-only, fixed capacity, no allocation, no exceptions: the host and the emulated MCU use the same
/// bus, so they run the same loop.

#include <array>
#include <cstddef>
#include <cstdint>

#include "diffbot/hal/can.hpp"

namespace diffbot::sim {

template <std::size_t kPorts = 4, std::size_t kDepth = 32>
class IdealCanBus {
 public:
  class Port {
   public:
    hal::CanTxResult send(const hal::CanFrame& f) {
      if (!hal::frame_valid(f)) {
        ++counters_.tx_dropped;
        return hal::CanTxResult::kInvalid;
      }
      ++counters_.tx_frames;
      bus_->deliver(index_, f);
      return hal::CanTxResult::kQueued;
    }

    bool receive(hal::CanRxFrame& rx) {
      if (count_ == 0) return false;
      rx = ring_[head_];
      head_ = (head_ + 1) % kDepth;
      --count_;
      ++counters_.rx_frames;
      return true;
    }

    bool set_filters(const hal::CanFilter* filters, std::size_t count) {
      if (count > hal::kMaxCanFilters) return false;
      for (std::size_t i = 0; i < count; ++i) filters_[i] = filters[i];
      filter_count_ = count;
      return true;
    }

    [[nodiscard]] hal::CanBusState state() const { return hal::CanBusState::kErrorActive; }
    [[nodiscard]] hal::CanCounters counters() const { return counters_; }
    void recover() {}

   private:
    friend class IdealCanBus;

    void push(const hal::CanFrame& f, std::uint64_t now_us) {
      if (!hal::filters_accept(filters_.data(), filter_count_, f.id)) {
        ++counters_.rx_filtered;
        return;
      }
      if (count_ == kDepth) {
        ++counters_.rx_overruns;
        return;
      }
      ring_[(head_ + count_) % kDepth] = hal::CanRxFrame{f, now_us};
      ++count_;
    }

    IdealCanBus* bus_ = nullptr;
    std::size_t index_ = 0;
    std::array<hal::CanRxFrame, kDepth> ring_{};
    std::size_t head_ = 0, count_ = 0;
    std::array<hal::CanFilter, hal::kMaxCanFilters> filters_{};
    std::size_t filter_count_ = 0;
    hal::CanCounters counters_{};
  };

  IdealCanBus() {
    for (std::size_t i = 0; i < kPorts; ++i) {
      ports_[i].bus_ = this;
      ports_[i].index_ = i;
    }
  }
  IdealCanBus(const IdealCanBus&) = delete;
  IdealCanBus& operator=(const IdealCanBus&) = delete;

  [[nodiscard]] Port& port(std::size_t i) { return ports_[i]; }
  /// The time stamped on frames delivered from now on [us].
  void set_time(std::uint64_t now_us) { now_us_ = now_us; }
  [[nodiscard]] std::uint64_t frames() const { return frames_; }

 private:
  void deliver(std::size_t from, const hal::CanFrame& f) {
    ++frames_;
    for (std::size_t i = 0; i < kPorts; ++i) {
      if (i != from) ports_[i].push(f, now_us_);
    }
  }

  std::array<Port, kPorts> ports_{};
  std::uint64_t now_us_ = 0;
  std::uint64_t frames_ = 0;
};

}  // namespace diffbot::sim
