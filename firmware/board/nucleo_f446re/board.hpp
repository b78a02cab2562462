#pragma once
/// NUCLEO-F446RE board support: clock tree, pins, the microsecond clock, the 100 Hz task release, the
/// independent watchdog, the CAN backend and the control loop that ties them to a task.
///
/// Pins (docs/firmware.md): CAN1_RX PA11, CAN1_TX PA12 (AF9) to a 3.3 V transceiver; motor-driver enable
/// PB5 (push-pull, high = enabled, low at reset and on any fault); LED LD2 PA5.
/// Interrupt priorities: TIM2 (clock wrap, deadline compare) 0, CAN1 TX/RX0/SCE 1, TIM6 (release) 2; faults
/// above them all.
/// Target only. Every call O(1), no allocation; start_board() is init time and bounded.

#include <cstdint>

#include "diffbot/board/control_loop.hpp"
#include "diffbot/board/cortex_m.hpp"
#include "diffbot/board/f446/bxcan.hpp"
#include "diffbot/board/f446/clock_tree.hpp"
#include "diffbot/board/f446/registers.hpp"
#include "diffbot/board/runtime.hpp"
#include "diffbot/hal/clock.hpp"

namespace diffbot::board::nucleo {

enum class ClockSource : std::uint8_t { kHse, kHsi, kFailed };

/// 180 MHz from the PLL: HSE bypass (ST-LINK's 8 MHz MCO) when present, else HSI. Over-drive on, 5 flash
/// wait states, APB1 45 MHz, APB2 90 MHz, clock security system on with HSE. kFailed: still on HSI 16 MHz.
ClockSource init_system_clock();

/// TIM2 (32-bit) at 1 MHz, extended to 64 bits by its overflow interrupt. Safe from any context.
class MicrosecondClock final {
 public:
  void start();
  [[nodiscard]] std::uint64_t now_us() const;
  void on_interrupt();  ///< TIM2 ISR

 private:
  volatile std::uint32_t high_ = 0;
};
static_assert(hal::MonotonicClock<MicrosecondClock>);

/// TIM6 update interrupt at 100 Hz releases the task; wait_next() sleeps (WFI) until the next release.
class TickTimer final {
 public:
  void start();
  /// Always true on the board (nothing asks the loop to stop); counts releases missed since the last call.
  bool wait_next();
  [[nodiscard]] std::uint32_t overruns() const { return overruns_; }
  /// A release arrived since wait_next() returned: the tick ran past its deadline.
  [[nodiscard]] bool release_pending() const { return releases_ != consumed_; }
  void on_interrupt();  ///< TIM6 ISR

 private:
  volatile std::uint32_t releases_ = 0;
  std::uint32_t consumed_ = 0;
  std::uint32_t overruns_ = 0;
};
static_assert(hal::PeriodicTimer<TickTimer>);

/// The synchronous period's sleep: WFI until a CAN frame arrives (CAN1 RX0) or the deadline passes (TIM2
/// channel 1 output compare on the microsecond clock, always enabled; a match re-arms only at the next
/// wrap, 71.6 min later, and then wakes the core once for nothing). The ISRs only count events.
class DeadlineWaiter final {
 public:
  explicit DeadlineWaiter(const MicrosecondClock& clock) : clock_(clock) {}
  void start();  ///< after the microsecond clock
  /// Sets the compare to `deadline_us` and sleeps until an interrupt; returns at once when an event came
  /// since the last call or the deadline has passed. Main loop only.
  void wait_until(std::uint64_t deadline_us);
  void on_compare_interrupt();                           ///< TIM2 ISR
  void on_frame_interrupt() { events_ = events_ + 1u; }  ///< CAN1 RX0 ISR

 private:
  const MicrosecondClock& clock_;
  volatile std::uint32_t events_ = 0;
  std::uint32_t seen_ = 0;
};

/// IWDG from the 32 kHz LSI: reload 400 at /4, 50 ms nominal (34..94 ms over the LSI's 17..47 kHz spread),
/// five ticks. Once started it cannot be stopped; it is frozen while a debugger halts the core.
class Watchdog final {
 public:
  static void start();
  static void feed();
  [[nodiscard]] static bool running();
  /// The last reset was the watchdog's (read once at start-up; the flags are then cleared).
  [[nodiscard]] static bool caused_last_reset();
};

using CanBus = f446::BxCan<MicrosecondClock>;

/// What a fault left behind in .noinit RAM (kept across the watchdog reset); see fault.cpp.
struct FaultRecord {
  std::uint32_t magic = 0;
  /// 1 HardFault, 2 MemManage, 3 BusFault, 4 UsageFault, 5 NMI, 6 unexpected, 7 panic
  std::uint32_t kind = 0;
  std::uint32_t pc = 0;  ///< stacked PC of the faulting code (0 for a panic)
  std::uint32_t lr = 0;
  std::uint32_t cfsr = 0;
  std::uint32_t hfsr = 0;
  std::uint32_t address = 0;  ///< MMFAR or BFAR when valid
  const char* reason = nullptr;
};
inline constexpr std::uint32_t kFaultMagic = 0xFA017EC0u;

struct Board {
  MicrosecondClock clock;
  TickTimer timer;
  DeadlineWaiter waiter{clock};
  CanBus can{block<f446::Can>(f446::kCan1Base), clock};
  ClockSource clock_source = ClockSource::kFailed;
  f446::BxCanInitResult can_init = f446::BxCanInitResult::kNoInitAck;
  bool watchdog_reset = false;   ///< the previous run ended in a watchdog reset
  FaultRecord previous_fault{};  ///< magic == kFaultMagic when the previous run ended in a fault
};

/// The board's single instance (statically constructed; interrupts reach it).
Board& board();

/// Init time: clock tree, pins (driver disabled), microsecond clock and its deadline compare, CAN at
/// 500 kbit/s, task release timer.
/// The watchdog starts in run_control_loop(). Panics (safe state) if the clock tree cannot run at 180 MHz.
Board& start_board();

void set_led(bool on);
void set_driver_enable(bool on);

/// What the fault handler calls to command the drives to 0 V: the task's enter_safe_state().
using SafeStateHook = void (*)(void* context);
void set_safe_state_hook(SafeStateHook hook, void* context);

/// The 100 Hz loop: wait for the release, run one period (board/control_loop.hpp), feed the watchdog only
/// after a healthy tick that finished before the next release. The task offers tick(now_us), healthy(),
/// report_overrun() and enter_safe_state(). A task that also offers the synchronous cycle (SyncPeriodTask)
/// and whose configuration asks for it runs run_sync_period(): the Sync at the release, then WFI until a
/// frame or the deadline compare (release + sync_deadline_us), polling after each wake-up, then the tick.
/// Otherwise run_period(): the tick at the release. Either way a late tick is reported to the task.
/// LED: slow blink (1 Hz) healthy, fast blink (5 Hz) unhealthy or late, steady on = fault (then the
/// watchdog resets the chip); for the first 3 s after a watchdog reset, a double flash per second instead
/// of the slow blink.
template <class Task>
[[noreturn]] void run_control_loop(Task& task) {
  Board& b = board();
  set_safe_state_hook([](void* t) { static_cast<Task*>(t)->enter_safe_state(); }, &task);
  Watchdog::start();
  set_driver_enable(true);
  bool sync = false;
  if constexpr (SyncPeriodTask<Task>) sync = task.sync();
  std::uint32_t tick = 0;
  for (;;) {
    (void)b.timer.wait_next();
    // Synchronous: run_sync_period() (control_loop.hpp), spelled out so the tick is inlined only once.
    std::uint64_t now_us = 0;
    if constexpr (SyncPeriodTask<Task>) {
      now_us = sync ? await_sync_due(task, b.clock, b.waiter) : b.clock.now_us();
    } else {
      now_us = b.clock.now_us();
    }
    const bool good = run_period(task, b.timer, now_us).feed_watchdog;
    if (good) Watchdog::feed();
    ++tick;
    const std::uint32_t phase = tick % 100u;
    const bool after_reset = b.watchdog_reset && tick < 300u;
    const bool healthy_led = after_reset ? (phase < 10u || (phase >= 20u && phase < 30u)) : phase < 50u;
    set_led(good ? healthy_led : (tick % 20u) < 10u);
  }
}

}  // namespace diffbot::board::nucleo
