#pragma once
/// A bus port as a node with its own clock sees it: receive timestamps converted from the world's time to
/// the node's (bus/node_clock.hpp). Everything else passes through. Header-only.

#include <cstddef>

#include "bus/node_clock.hpp"
#include "diffbot/hal/can.hpp"

namespace diffbot::sim {

template <hal::CanBus Inner>
class LocalTimePort {
 public:
  LocalTimePort(Inner& inner, NodeClock clock) : inner_(inner), clock_(clock) {}

  hal::CanTxResult send(const hal::CanFrame& f) { return inner_.send(f); }
  bool receive(hal::CanRxFrame& rx) {
    if (!inner_.receive(rx)) return false;
    rx.timestamp_us = clock_.local(rx.timestamp_us);
    return true;
  }
  bool set_filters(const hal::CanFilter* filters, std::size_t count) {
    return inner_.set_filters(filters, count);
  }
  [[nodiscard]] hal::CanBusState state() const { return inner_.state(); }
  [[nodiscard]] hal::CanCounters counters() const { return inner_.counters(); }
  void recover() { inner_.recover(); }

 private:
  Inner& inner_;
  NodeClock clock_;
};

}  // namespace diffbot::sim
