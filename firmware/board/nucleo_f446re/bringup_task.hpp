#pragma once
/// A stand-in task for bringing a board up before (or without) the application: the calls the board's loop
/// makes of the control task, so it exercises the same loop, CAN backend, watchdog and fault path.
/// Per tick it drains the receive queue, answers echo requests, runs one float32 controller step
/// (Ionc<float>, default settings, robot at rest at the reference) timed with the DWT cycle counter, and at
/// 10 Hz reports on CAN:
///   0x7F0 status: tick count (u32), controller cycles last (u16, saturating), max (u16, saturating)
///   0x7F1 counters: rx frames (u16), tx dropped (u16), error frames (u16), bus-off events (u8), state (u8)
///   0x7F2 previous run (1 Hz): fault kind (u8, 0 none), watchdog reset (u8), 0, 0, faulting PC (u32)
///   0x7E0 -> 0x7E8 echo of any frame sent to 0x7E0
///   0x7FF safe state ("SAFE", 4 bytes) from enter_safe_state()
/// Diagnostic identifiers at the bottom of the priority range, outside the protocol's. O(1), no allocation.

#include <cstdint>

#include "board.hpp"
#include "diffbot/board/cortex_m.hpp"
#include "diffbot/core/defaults.hpp"
#include "diffbot/hal/can.hpp"

namespace diffbot::board::nucleo {

template <hal::CanBus Bus>
class BringupTask {
 public:
  explicit BringupTask(Bus& bus) : bus_(bus) {}

  bool configure() {
    cortex_m::start_cycle_counter();
    return controller_.configure(core::default_ionc_settings<float>());
  }

  void tick(std::uint64_t now_us) {
    Bus& bus = bus_;
    hal::CanRxFrame rx;
    for (int i = 0; i < 16 && bus.receive(rx); ++i) {
      if (rx.frame.id == kEchoRequest && !(rx.frame.flags & hal::kCanFlagExtended)) {
        hal::CanFrame echo = rx.frame;
        echo.id = kEchoReply;
        (void)bus.send(echo);
      }
    }
    core::IoncInput<float> in;
    for (auto& p : in.reference) p.setZero();
    const std::uint32_t start = cortex_m::cycle_count();
    const core::IoncOutput<float> out = controller_.step(in);
    const std::uint32_t cycles = cortex_m::cycle_count() - start;
    last_cycles_ = cycles;
    if (cycles > max_cycles_) max_cycles_ = cycles;
    ++ticks_;
    healthy_ = out.valid && now_us >= last_now_us_;
    last_now_us_ = now_us;
    if (ticks_ % 10u == 0u) report(bus);
  }

  [[nodiscard]] bool healthy() const { return healthy_; }

  /// A late tick is visible in the cycle counts it reports; nothing else to do here.
  void report_overrun() { ++overruns_; }

  void enter_safe_state() {
    Bus& bus = bus_;
    hal::CanFrame f;
    f.id = kSafeState;
    f.dlc = 4;
    f.data = {'S', 'A', 'F', 'E', 0, 0, 0, 0};
    (void)bus.send(f);
  }

 private:
  static constexpr std::uint32_t kStatus = 0x7F0;
  static constexpr std::uint32_t kCounters = 0x7F1;
  static constexpr std::uint32_t kPreviousRun = 0x7F2;
  static constexpr std::uint32_t kEchoRequest = 0x7E0;
  static constexpr std::uint32_t kEchoReply = 0x7E8;
  static constexpr std::uint32_t kSafeState = 0x7FF;

  static std::uint16_t saturate16(std::uint32_t v) {
    return static_cast<std::uint16_t>(v > 0xFFFFu ? 0xFFFFu : v);
  }

  static void put16(hal::CanFrame& f, unsigned at, std::uint32_t v) {
    f.data[at] = static_cast<std::uint8_t>(v);
    f.data[at + 1] = static_cast<std::uint8_t>(v >> 8);
  }

  void report(Bus& bus) {
    hal::CanFrame s;
    s.id = kStatus;
    s.dlc = 8;
    put16(s, 0, ticks_);
    put16(s, 2, ticks_ >> 16);
    put16(s, 4, saturate16(last_cycles_));
    put16(s, 6, saturate16(max_cycles_));
    (void)bus.send(s);
    const hal::CanCounters c = bus.counters();
    hal::CanFrame k;
    k.id = kCounters;
    k.dlc = 8;
    put16(k, 0, saturate16(c.rx_frames));
    put16(k, 2, saturate16(c.tx_dropped));
    put16(k, 4, saturate16(c.error_frames));
    k.data[6] = static_cast<std::uint8_t>(c.bus_off_events > 0xFFu ? 0xFFu : c.bus_off_events);
    k.data[7] = static_cast<std::uint8_t>(bus.state());
    (void)bus.send(k);
    if (ticks_ % 100u == 0u) {
      const Board& b = board();
      const bool fault = b.previous_fault.magic == kFaultMagic;
      hal::CanFrame p;
      p.id = kPreviousRun;
      p.dlc = 8;
      p.data[0] = static_cast<std::uint8_t>(fault ? b.previous_fault.kind : 0u);
      p.data[1] = b.watchdog_reset ? 1 : 0;
      put16(p, 4, fault ? b.previous_fault.pc : 0u);
      put16(p, 6, fault ? b.previous_fault.pc >> 16 : 0u);
      (void)bus.send(p);
    }
  }

  Bus& bus_;
  core::Ionc<float> controller_{};
  std::uint32_t ticks_ = 0;
  std::uint32_t overruns_ = 0;
  std::uint32_t last_cycles_ = 0;
  std::uint32_t max_cycles_ = 0;
  std::uint64_t last_now_us_ = 0;
  bool healthy_ = false;
};

}  // namespace diffbot::board::nucleo
