// NUCLEO-F446RE bring-up: clock tree (RM0390 6.3), pins (7.4), TIM2/TIM6 (18, 20), IWDG (19), bxCAN.
#include "board.hpp"

namespace diffbot::board::nucleo {
namespace {

using namespace diffbot::board::f446;

Rcc& rcc() { return block<Rcc>(kRccBase); }
Gpio& gpio_a() { return block<Gpio>(kGpioABase); }
Gpio& gpio_b() { return block<Gpio>(kGpioBBase); }
Timer& tim2() { return block<Timer>(kTim2Base); }
Timer& tim6() { return block<Timer>(kTim6Base); }
Iwdg& iwdg() { return block<Iwdg>(kIwdgBase); }

constexpr unsigned kLedPin = 5;           // PA5, LD2
constexpr unsigned kDriverEnablePin = 5;  // PB5
constexpr unsigned kCanRxPin = 11;        // PA11, AF9
constexpr unsigned kCanTxPin = 12;        // PA12, AF9
constexpr std::uint32_t kAfCan1 = 9;
constexpr std::uint32_t kWaitBudget = 500000u;  // polls; HSE start-up is ~2 ms, PLL lock ~0.1 ms

bool wait_set(const Reg32& reg, std::uint32_t mask) {
  for (std::uint32_t i = 0; i < kWaitBudget; ++i) {
    if ((reg & mask) == mask) return true;
  }
  return false;
}

void set_field(Reg32& reg, unsigned shift, unsigned width, std::uint32_t value) {
  const std::uint32_t mask = ((1u << width) - 1u) << shift;
  reg = (reg & ~mask) | bits(value, shift, width);
}

void output_pin(Gpio& port, unsigned pin) {
  port.bsrr = 1u << (pin + 16u);            // low before it drives
  set_field(port.pupdr, 2u * pin, 2, 2);    // pull-down while the mode switches
  set_field(port.otyper, pin, 1, 0);        // push-pull
  set_field(port.ospeedr, 2u * pin, 2, 0);  // low speed
  set_field(port.moder, 2u * pin, 2, 1);    // output
}

void alternate_pin(Gpio& port, unsigned pin, std::uint32_t af, std::uint32_t pull) {
  set_field(port.afr[pin / 8u], 4u * (pin % 8u), 4, af);
  set_field(port.otyper, pin, 1, 0);
  set_field(port.ospeedr, 2u * pin, 2, 2);  // fast
  set_field(port.pupdr, 2u * pin, 2, pull);
  set_field(port.moder, 2u * pin, 2, 2);
}

void init_pins() {
  rcc().ahb1enr = rcc().ahb1enr | rcc::kAhb1GpioA | rcc::kAhb1GpioB;
  (void)rcc().ahb1enr;  // read back: two AHB cycles before the first GPIO access (RM0390 6.3.12 note)
  output_pin(gpio_b(), kDriverEnablePin);  // first: the driver stays disabled through start-up
  output_pin(gpio_a(), kLedPin);
  alternate_pin(gpio_a(), kCanRxPin, kAfCan1, 1);  // pull-up: recessive when no transceiver is fitted
  alternate_pin(gpio_a(), kCanTxPin, kAfCan1, 0);
}

Board g_board;
volatile bool g_watchdog_running = false;
SafeStateHook g_safe_state_hook = nullptr;
void* g_safe_state_context = nullptr;

}  // namespace

ClockSource init_system_clock() {
  using namespace diffbot::board::f446;
  Pwr& pwr = block<Pwr>(kPwrBase);
  Flash& flash_if = block<Flash>(kFlashBase);
  rcc().apb1enr = rcc().apb1enr | rcc::kApb1Pwr;
  (void)rcc().apb1enr;
  set_field(pwr.cr, pwr::kCrVos, 2, 3);  // scale 1, required for 168..180 MHz

  rcc().cr = rcc().cr | rcc::kCrHseBypass | rcc::kCrHseOn;
  const bool hse = wait_set(rcc().cr, rcc::kCrHseReady);
  if (!hse) rcc().cr = rcc().cr & ~(rcc::kCrHseOn | rcc::kCrHseBypass);
  const PllPlan& plan = hse ? kPllFromHse : kPllFromHsi;
  rcc().pllcfgr = bits(plan.m, rcc::kPllcfgrM, 6) | bits(plan.n, rcc::kPllcfgrN, 9) |
                  bits(plan.p / 2u - 1u, rcc::kPllcfgrP, 2) | (hse ? rcc::kPllcfgrSrcHse : 0u) |
                  bits(plan.q, rcc::kPllcfgrQ, 4) | bits(2, rcc::kPllcfgrR, 3);
  rcc().cr = rcc().cr | rcc::kCrPllOn;
  if (!wait_set(rcc().cr, rcc::kCrPllReady)) return ClockSource::kFailed;

  // Over-drive (RM0390 5.1.4) before raising HCLK above 168 MHz.
  pwr.cr = pwr.cr | pwr::kCrOverDrive;
  if (!wait_set(pwr.csr, pwr::kCsrOverDriveReady)) return ClockSource::kFailed;
  pwr.cr = pwr.cr | pwr::kCrOverDriveSwitch;
  if (!wait_set(pwr.csr, pwr::kCsrOverDriveSwitchReady)) return ClockSource::kFailed;

  // Flash wait states before the faster clock, and verified (RM0390 3.5.1).
  flash_if.acr = bits(kFlashWaitStates, flash::kAcrLatency, 4) | flash::kAcrPrefetch | flash::kAcrICache |
                 flash::kAcrDCache;
  if (field(flash_if.acr, flash::kAcrLatency, 4) != kFlashWaitStates) return ClockSource::kFailed;

  rcc().cfgr = bits(0, rcc::kCfgrHpre, 4) | bits(5, rcc::kCfgrPpre1, 3) | bits(4, rcc::kCfgrPpre2, 3) |
               bits(2, rcc::kCfgrSw, 2);
  for (std::uint32_t i = 0; i < kWaitBudget; ++i) {
    if (field(rcc().cfgr, rcc::kCfgrSws, 2) == 2u) {
      if (hse) rcc().cr = rcc().cr | rcc::kCrCssOn;  // HSE loss -> NMI -> safe state
      return hse ? ClockSource::kHse : ClockSource::kHsi;
    }
  }
  return ClockSource::kFailed;
}

// --- Microsecond clock: TIM2 -------------------------------------------------------------------------------

void MicrosecondClock::start() {
  rcc().apb1enr = rcc().apb1enr | rcc::kApb1Tim2;
  (void)rcc().apb1enr;
  Timer& t = tim2();
  t.cr1 = tim::kCr1UpdateOnOverflowOnly;
  t.psc = kMicrosecondPrescaler - 1u;
  t.arr = 0xFFFFFFFFu;
  t.egr = tim::kEgrUpdate;  // load the prescaler now
  t.sr = 0u;
  t.dier = tim::kDierUpdate;
  cortex_m::nvic_set_priority(kIrqTim2, 0);
  cortex_m::nvic_enable(kIrqTim2);
  t.cr1 = t.cr1 | tim::kCr1Enable;
}

std::uint64_t MicrosecondClock::now_us() const {
  std::uint32_t high = 0;
  std::uint32_t low = 0;
  std::uint32_t sr = 0;
  for (;;) {
    high = high_;
    low = tim2().cnt;
    sr = tim2().sr;
    if (high == high_) break;  // no overflow interrupt ran in between
  }
  // Wrapped but the interrupt has not run yet (we are in an equal or higher priority context).
  if ((sr & tim::kSrUpdate) && low < 0x80000000u) ++high;
  return (static_cast<std::uint64_t>(high) << 32) | low;
}

void MicrosecondClock::on_interrupt() {
  if (tim2().sr & tim::kSrUpdate) {
    tim2().sr = ~tim::kSrUpdate;  // rc_w0: writing 1 elsewhere leaves the other flags
    high_ = high_ + 1u;
  }
}

// --- Deadline wake: TIM2 channel 1 -------------------------------------------------------------------------

// Output compare, frozen mode (CCMR1 and CCER at reset: no pin, no preload, CCR1 takes effect at once);
// CC1IF is set when CNT matches CCR1 (RM0390 17.3.8 output compare mode, 17.4.13 TIMx_CCR1).
void DeadlineWaiter::start() {
  Timer& t = tim2();
  t.ccr1 = 0xFFFFFFFFu;
  t.sr = ~tim::kSrCc1;
  t.dier = t.dier | tim::kDierCc1;
  seen_ = events_;
}

void DeadlineWaiter::wait_until(std::uint64_t deadline_us) {
  // TIM2 counts the low word of the microsecond time; the deadline is less than a wrap ahead.
  tim2().ccr1 = static_cast<std::uint32_t>(deadline_us);
  // Masked, an interrupt that comes from here on still ends the WFI (it pends) and is taken after
  // enable_irq(); one taken since the last call (after the task last polled) is in events_: no sleep.
  cortex_m::disable_irq();
  if (events_ == seen_ && clock_.now_us() < deadline_us) cortex_m::wfi();
  cortex_m::enable_irq();
  seen_ = events_;
}

void DeadlineWaiter::on_compare_interrupt() {
  if (tim2().sr & tim::kSrCc1) {
    tim2().sr = ~tim::kSrCc1;
    events_ = events_ + 1u;
  }
}

// --- Task release: TIM6 ------------------------------------------------------------------------------------

void TickTimer::start() {
  rcc().apb1enr = rcc().apb1enr | rcc::kApb1Tim6;
  (void)rcc().apb1enr;
  Timer& t = tim6();
  t.cr1 = tim::kCr1UpdateOnOverflowOnly;
  t.psc = kTickPrescaler - 1u;
  t.arr = kTickReload - 1u;
  t.egr = tim::kEgrUpdate;
  t.sr = 0u;
  t.dier = tim::kDierUpdate;
  consumed_ = releases_;
  cortex_m::nvic_set_priority(kIrqTim6Dac, 2);
  cortex_m::nvic_enable(kIrqTim6Dac);
  t.cr1 = t.cr1 | tim::kCr1Enable;
}

bool TickTimer::wait_next() {
  // Masked around the check: a release between the check and the WFI still ends the WFI (it pends), so
  // the loop never sleeps through it until the next interrupt.
  for (;;) {
    cortex_m::disable_irq();
    const bool released = releases_ != consumed_;
    if (!released) cortex_m::wfi();
    cortex_m::enable_irq();
    if (released) break;
  }
  const std::uint32_t now = releases_;
  overruns_ += now - consumed_ - 1u;
  consumed_ = now;
  return true;
}

void TickTimer::on_interrupt() {
  if (tim6().sr & tim::kSrUpdate) {
    tim6().sr = ~tim::kSrUpdate;
    releases_ = releases_ + 1u;
  }
}

// --- Watchdog ----------------------------------------------------------------------------------------------

void Watchdog::start() {
  block<DbgMcu>(kDbgMcuBase).apb1_fz =
      block<DbgMcu>(kDbgMcuBase).apb1_fz | dbgmcu::kApb1IwdgStop | dbgmcu::kApb1Tim6Stop;
  iwdg().kr = iwdg::kKeyStart;  // starts the LSI as well
  iwdg().kr = iwdg::kKeyUnlock;
  iwdg().pr = 0u;  // /4: 8 kHz
  iwdg().rlr = 400u;
  for (std::uint32_t i = 0; i < kWaitBudget && (iwdg().sr & (iwdg::kSrPrescalerBusy | iwdg::kSrReloadBusy));
       ++i) {
  }
  iwdg().kr = iwdg::kKeyFeed;
  g_watchdog_running = true;
}

bool Watchdog::running() { return g_watchdog_running; }

void Watchdog::feed() { iwdg().kr = iwdg::kKeyFeed; }

bool Watchdog::caused_last_reset() { return board().watchdog_reset; }

// --- Board
// ---------------------------------------------------------------------------------------------------

Board& board() { return g_board; }

void set_led(bool on) { gpio_a().bsrr = on ? (1u << kLedPin) : (1u << (kLedPin + 16u)); }
void set_driver_enable(bool on) {
  gpio_b().bsrr = on ? (1u << kDriverEnablePin) : (1u << (kDriverEnablePin + 16u));
}

void set_safe_state_hook(SafeStateHook hook, void* context) {
  cortex_m::disable_irq();
  g_safe_state_hook = hook;
  g_safe_state_context = context;
  cortex_m::enable_irq();
}

extern FaultRecord g_fault_record;  // fault.cpp, in .noinit

Board& start_board() {
  Board& b = g_board;
  if (g_fault_record.magic == kFaultMagic) b.previous_fault = g_fault_record;
  g_fault_record.magic = 0;
  b.watchdog_reset = (rcc().csr & rcc::kCsrIwdgReset) != 0u;
  rcc().csr = rcc().csr | rcc::kCsrRemoveFlags;
  init_pins();
  b.clock_source = init_system_clock();
  if (b.clock_source == ClockSource::kFailed) panic("clock tree");
  b.clock.start();
  b.waiter.start();
  rcc().apb1enr = rcc().apb1enr | rcc::kApb1Can1;
  (void)rcc().apb1enr;
  b.can_init = b.can.init(BxCanConfig{});
  if (b.can_init == BxCanInitResult::kNoInitAck || b.can_init == BxCanInitResult::kInvalidTiming)
    panic("bxcan init");
  for (const unsigned irq : {kIrqCan1Tx, kIrqCan1Rx0, kIrqCan1Sce}) {
    cortex_m::nvic_set_priority(irq, 1);
    cortex_m::nvic_enable(irq);
  }
  b.timer.start();
  return b;
}

}  // namespace diffbot::board::nucleo

// --- Interrupt handlers named in the vector table (startup.cpp)
// ---------------------------------------------
extern "C" {
void diffbot_tim2_irq() {
  diffbot::board::nucleo::board().clock.on_interrupt();
  diffbot::board::nucleo::board().waiter.on_compare_interrupt();
}
void diffbot_tim6_irq() { diffbot::board::nucleo::board().timer.on_interrupt(); }
void diffbot_can1_tx_irq() { diffbot::board::nucleo::board().can.on_tx_interrupt(); }
void diffbot_can1_rx0_irq() {
  diffbot::board::nucleo::board().can.on_rx0_interrupt();
  diffbot::board::nucleo::board().waiter.on_frame_interrupt();  // wakes the synchronous period's poll
}
void diffbot_can1_sce_irq() { diffbot::board::nucleo::board().can.on_status_interrupt(); }

// Used by fault.cpp, which must not depend on the task type.
void diffbot_board_command_safe_state() {
  using namespace diffbot::board;
  nucleo::CanBus& can = nucleo::board().can;
  if (!(block<f446::Rcc>(f446::kRccBase).apb1enr & f446::rcc::kApb1Can1) || !can.usable()) return;
  can.abort_pending();
  if (nucleo::g_safe_state_hook != nullptr) nucleo::g_safe_state_hook(nucleo::g_safe_state_context);
  // About 2 ms at 180 MHz for the mailboxes to empty: a frame takes ~0.25 ms at 500 kbit/s.
  for (std::uint32_t i = 0; i < 100000u; ++i) {
    if (can.flush_without_interrupts()) break;
  }
}
}
