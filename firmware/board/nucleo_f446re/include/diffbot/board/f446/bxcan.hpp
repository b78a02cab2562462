#pragma once
/// The STM32F446 bxCAN controller (CAN1) as a `diffbot::hal::CanBus` backend (RM0390 chapter 30).
///
///   receive:  the FIFO 0 interrupt copies each frame, stamped with the microsecond clock, into a fixed
///             SPSC ring; receive() pops it in the control task. Ring full or FIFO overrun: rx_overruns.
///   send:     straight into a free transmit mailbox (3) when nothing is queued, else into a fixed software
///             queue the mailbox-empty interrupt drains in order; both full: kBufferFull, never waits.
///   filters:  set_filters() programs hardware banks 0..13 (32-bit mask mode, FIFO 0): one bank per filter,
///             11-bit filters match standard frames only, wider ones extended frames. No filters: accept all.
///   errors:   the status-change interrupt counts error frames (LEC), bus-off entries and exits. On entering
///             bus-off every pending transmission is aborted and dropped, so no stale command goes out after
///             recovery. Recovery is automatic (ABOM, 128 x 11 recessive bits) or, with it off, requested by
///             recover(), which enters initialisation and leaves it on a later call without waiting.
///
/// Contract: every call O(1) (bounded by the 3 mailboxes / FIFO depth), no allocation, non-blocking except
/// init() (init time only, bounded by its budget). send/receive/set_filters/recover from the control task;
/// on_*_interrupt() from the matching ISRs only, all three CAN interrupts at one NVIC priority (they share
/// the transmit queue's consumer side). The register block and clock are injected, so the logic is
/// tested on the host against a plain memory block.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "diffbot/board/f446/clock_tree.hpp"
#include "diffbot/board/f446/registers.hpp"
#include "diffbot/board/interrupt_lock.hpp"
#include "diffbot/board/spsc_ring.hpp"
#include "diffbot/hal/can.hpp"
#include "diffbot/hal/clock.hpp"

namespace diffbot::board::f446 {

// --- Register encoding, pure ---------------------------------------------------------------------------

/// TIxR value of a frame (identifier, IDE, RTR), without the transmit request bit.
[[nodiscard]] constexpr std::uint32_t id_register(const hal::CanFrame& f) {
  const std::uint32_t rtr = (f.flags & hal::kCanFlagRemote) ? can::kIdRemote : 0u;
  if (f.flags & hal::kCanFlagExtended) {
    return ((f.id & hal::kCanExtendedIdMask) << can::kIdExtendedShift) | can::kIdExtended | rtr;
  }
  return ((f.id & hal::kCanStandardIdMask) << can::kIdStandardShift) | rtr;
}

/// Data bytes 0-3 (low) or 4-7 (high) as the little-endian mailbox word.
[[nodiscard]] constexpr std::uint32_t data_word(const hal::CanFrame& f, unsigned first) {
  return static_cast<std::uint32_t>(f.data[first]) | (static_cast<std::uint32_t>(f.data[first + 1]) << 8) |
         (static_cast<std::uint32_t>(f.data[first + 2]) << 16) |
         (static_cast<std::uint32_t>(f.data[first + 3]) << 24);
}

/// The frame in a receive mailbox. DLC 9..15 (8 bytes in classic CAN) reads as 8.
[[nodiscard]] constexpr hal::CanFrame frame_from_mailbox(std::uint32_t rir, std::uint32_t rdtr,
                                                         std::uint32_t rdlr, std::uint32_t rdhr) {
  hal::CanFrame f;
  if (rir & can::kIdExtended) {
    f.id = (rir >> can::kIdExtendedShift) & hal::kCanExtendedIdMask;
    f.flags = hal::kCanFlagExtended;
  } else {
    f.id = (rir >> can::kIdStandardShift) & hal::kCanStandardIdMask;
  }
  if (rir & can::kIdRemote) f.flags = static_cast<std::uint8_t>(f.flags | hal::kCanFlagRemote);
  const std::uint32_t dlc = rdtr & 0xFu;
  f.dlc = static_cast<std::uint8_t>(dlc > hal::kCanMaxDlc ? hal::kCanMaxDlc : dlc);
  for (unsigned i = 0; i < 4; ++i) {
    f.data[i] = static_cast<std::uint8_t>(rdlr >> (8u * i));
    f.data[i + 4] = static_cast<std::uint8_t>(rdhr >> (8u * i));
  }
  return f;
}

struct FilterBankValue {
  std::uint32_t fr1 = 0;  ///< identifier
  std::uint32_t fr2 = 0;  ///< mask (1 = must match)
};

/// A 32-bit mask-mode bank for one filter. Filters within 11 bits match standard frames only (the IDE bit
/// is compared); wider filters match extended frames. RTR is not compared.
[[nodiscard]] constexpr FilterBankValue filter_bank(const hal::CanFilter& f) {
  if ((f.id | f.mask) <= hal::kCanStandardIdMask) {
    return {f.id << can::kIdStandardShift, (f.mask << can::kIdStandardShift) | can::kIdExtended};
  }
  return {((f.id & hal::kCanExtendedIdMask) << can::kIdExtendedShift) | can::kIdExtended,
          ((f.mask & hal::kCanExtendedIdMask) << can::kIdExtendedShift) | can::kIdExtended};
}

[[nodiscard]] constexpr hal::CanBusState state_from_esr(std::uint32_t esr) {
  if (esr & can::kEsrBusOff) return hal::CanBusState::kBusOff;
  if (esr & can::kEsrPassive) return hal::CanBusState::kErrorPassive;
  return hal::CanBusState::kErrorActive;
}

// --- Driver ------------------------------------------------------------------------------------------------

struct BxCanConfig {
  BitTiming timing = kCanTiming;  ///< 500 kbit/s from the 45 MHz APB1 clock
  bool automatic_bus_off_recovery = true;
  bool loopback = false;  ///< test modes (RM0390 section 30.5): internal loop-back,
  bool silent = false;    ///< and listen-only
};

enum class BxCanInitResult : std::uint8_t {
  kOk,             ///< running and synchronised to the bus
  kWaitingForBus,  ///< configured; joins the bus once it sees 11 recessive bits (no bus or transceiver yet)
  kNoInitAck,      ///< the peripheral never acknowledged initialisation mode (clock off or broken)
  kInvalidTiming,
};

template <hal::MonotonicClock Clock, std::size_t RxCapacity = 32, std::size_t TxCapacity = 16>
class BxCan final {
 public:
  BxCan(Can& registers, const Clock& clock) : regs_(registers), clock_(clock) {}
  BxCan(const BxCan&) = delete;
  BxCan& operator=(const BxCan&) = delete;

  /// Init time only: bit timing, mode, accept-all filter, interrupts. Waits at most `budget` register polls
  /// per handshake. The NVIC lines are the board's business.
  BxCanInitResult init(const BxCanConfig& c, std::uint32_t budget = 1000000u) {
    if (!c.timing.valid()) return BxCanInitResult::kInvalidTiming;
    automatic_recovery_ = c.automatic_bus_off_recovery;
    regs_.mcr = (regs_.mcr & ~can::kMcrSleep) | can::kMcrInitRequest;
    if (!wait_for(can::kMsrInitAck, can::kMsrInitAck, budget)) return BxCanInitResult::kNoInitAck;
    // Frozen while a debugger halts the core; transmit by identifier priority; retransmit on error.
    regs_.mcr = can::kMcrInitRequest | can::kMcrDebugFreeze |
                (c.automatic_bus_off_recovery ? can::kMcrAutoBusOff : 0u);
    regs_.btr = btr_value(c.timing, c.loopback, c.silent);
    (void)set_filters(nullptr, 0);
    regs_.ier = can::kIerFifo0Pending | can::kIerFifo0Overrun | can::kIerTxEmpty | can::kIerErrorWarning |
                can::kIerErrorPassive | can::kIerBusOff | can::kIerLastError | can::kIerError;
    regs_.mcr = regs_.mcr & ~can::kMcrInitRequest;
    if (!wait_for(can::kMsrInitAck, 0u, budget)) return BxCanInitResult::kWaitingForBus;
    return BxCanInitResult::kOk;
  }

  // --- hal::CanBus -----------------------------------------------------------------------------------------

  hal::CanTxResult send(const hal::CanFrame& f) {
    InterruptLock lock;  // the status interrupt also drops (aborts) frames and counts them
    if (!hal::frame_valid(f)) return dropped(hal::CanTxResult::kInvalid);
    if (bus_off_ || (regs_.esr & can::kEsrBusOff)) return dropped(hal::CanTxResult::kBusOff);
    // Queued frames first (normally the mailbox-empty interrupt has already moved them), then this one.
    std::uint32_t empty = regs_.tsr & kAllMailboxesEmpty;
    hal::CanFrame queued;
    while (empty != 0u && tx_queue_.pop(queued)) empty = write_mailbox(empty, queued);
    if (tx_queue_.empty() && empty != 0u) {
      (void)write_mailbox(empty, f);
    } else if (!tx_queue_.push(f)) {
      return dropped(hal::CanTxResult::kBufferFull);
    }
    bump(tx_frames_);
    return hal::CanTxResult::kQueued;
  }

  bool receive(hal::CanRxFrame& out) {
    {
      InterruptLock lock;
      track_bus_state(regs_.esr);
    }
    if (!rx_ring_.pop(out)) return false;
    bump(rx_frames_);
    return true;
  }

  bool set_filters(const hal::CanFilter* filters, std::size_t count) {
    if (count > hal::kMaxCanFilters || count > can::kCan1FilterBanks || (count > 0 && filters == nullptr))
      return false;
    constexpr std::uint32_t kCan1Banks = (1u << can::kCan1FilterBanks) - 1u;
    regs_.fmr = (regs_.fmr & ~(0x3Fu << can::kFmrCan2Start)) | (can::kCan1FilterBanks << can::kFmrCan2Start) |
                can::kFmrInit;
    regs_.fa1r = regs_.fa1r & ~kCan1Banks;
    regs_.fm1r = regs_.fm1r & ~kCan1Banks;    // mask mode
    regs_.fs1r = regs_.fs1r | kCan1Banks;     // 32-bit scale
    regs_.ffa1r = regs_.ffa1r & ~kCan1Banks;  // FIFO 0
    const std::size_t banks = count == 0 ? 1 : count;
    for (std::size_t i = 0; i < banks; ++i) {
      const FilterBankValue v = count == 0 ? FilterBankValue{} : filter_bank(filters[i]);
      regs_.bank[i].fr1 = v.fr1;
      regs_.bank[i].fr2 = v.fr2;
    }
    regs_.fa1r = regs_.fa1r | ((1u << banks) - 1u);
    regs_.fmr = regs_.fmr & ~can::kFmrInit;
    return true;
  }

  [[nodiscard]] hal::CanBusState state() const {
    if (recovery_pending_) return hal::CanBusState::kBusOff;
    return state_from_esr(regs_.esr);
  }

  [[nodiscard]] hal::CanCounters counters() const {
    hal::CanCounters c;
    c.tx_frames = tx_frames_.load(std::memory_order_relaxed);
    c.tx_dropped = tx_dropped_.load(std::memory_order_relaxed);
    c.rx_frames = rx_frames_.load(std::memory_order_relaxed);
    c.rx_overruns = rx_overruns_.load(std::memory_order_relaxed);
    c.rx_filtered = 0;  // filtering is in hardware: rejected frames are never seen
    c.error_frames = error_frames_.load(std::memory_order_relaxed);
    c.bus_off_events = bus_off_events_.load(std::memory_order_relaxed);
    c.bus_off_recoveries = bus_off_recoveries_.load(std::memory_order_relaxed);
    const std::uint32_t esr = regs_.esr;
    c.tx_error_counter = static_cast<std::uint8_t>(field(esr, can::kEsrTec, 8));
    c.rx_error_counter = static_cast<std::uint8_t>(field(esr, can::kEsrRec, 8));
    return c;
  }

  /// With automatic recovery the hardware is already recovering: no-op. Otherwise requests initialisation
  /// mode now and leaves it on a later receive(), once acknowledged; leaving it starts the recovery sequence.
  void recover() {
    InterruptLock lock;
    if (automatic_recovery_ || recovery_pending_ || !(regs_.esr & can::kEsrBusOff)) return;
    regs_.mcr = regs_.mcr | can::kMcrInitRequest;
    recovery_pending_ = true;
  }

  // --- Interrupt entry points ----------------------------------------------------------------------------

  /// CAN1_RX0: copy every pending FIFO 0 frame into the ring.
  void on_rx0_interrupt() {
    const std::uint64_t now = clock_.now_us();
    std::uint32_t rf0r = regs_.rf0r;
    if (rf0r & can::kRfrOverrun) {
      bump(rx_overruns_);
      regs_.rf0r = can::kRfrOverrun | can::kRfrFull;  // write 1 to clear
    }
    const std::uint32_t pending = field(rf0r, can::kRfrPending, 2);
    for (std::uint32_t i = 0; i < pending; ++i) {
      const CanRxMailbox& m = regs_.rx[0];
      const hal::CanRxFrame r{frame_from_mailbox(m.rir, m.rdtr, m.rdlr, m.rdhr), now};
      regs_.rf0r = can::kRfrRelease;
      if (!rx_ring_.push(r)) bump(rx_overruns_);
    }
  }

  /// CAN1_TX: a mailbox became free; refill from the software queue in order.
  void on_tx_interrupt() {
    // Write 1 to clear RQCPx (and TXOK/ALST/TERR). The mailbox-empty bits are read-only; writing them back
    // changes nothing in hardware and keeps a memory-backed stand-in (the host tests) consistent.
    std::uint32_t empty = regs_.tsr & kAllMailboxesEmpty;
    regs_.tsr = kRequestCompleteBits | empty;
    // Mailboxes taken here are tracked locally: the hardware clears TMEx on the request, a stand-in does not.
    hal::CanFrame f;
    while (empty != 0u && tx_queue_.pop(f)) empty = write_mailbox(empty, f);
  }

  /// CAN1_SCE: error, error-passive, bus-off.
  void on_status_interrupt() {
    const std::uint32_t esr = regs_.esr;
    const std::uint32_t lec = field(esr, can::kEsrLastError, 3);
    if (lec != 0u && lec != 7u) bump(error_frames_);
    // LEC = 7 (set by software): the next error shows as a change. The status bits and error counters are
    // read-only and written back unchanged (see on_tx_interrupt).
    regs_.esr = (7u << can::kEsrLastError) | (esr & ~(7u << can::kEsrLastError));
    track_bus_state(esr);
    regs_.msr = can::kMsrErrorInterrupt;  // write 1 to clear ERRI
  }

  // --- Fault path (HardFault handler, interrupts off) -----------------------------------------------------

  /// True when a frame sent now can reach the bus: not in init or sleep, not bus-off.
  [[nodiscard]] bool usable() const {
    return !(regs_.msr & (can::kMsrInitAck | can::kMsrSleepAck)) && !(regs_.esr & can::kEsrBusOff);
  }

  /// Aborts every pending mailbox and empties the software queue (counted as dropped), so the safe-state
  /// frame goes out next.
  void abort_pending() {
    regs_.tsr = can::kTsrAbortRequest0 | (can::kTsrAbortRequest0 << 8) | (can::kTsrAbortRequest0 << 16);
    hal::CanFrame f;
    while (tx_queue_.pop(f)) bump(tx_dropped_);
  }

  /// Without interrupts: moves queued frames into mailboxes as they free up. True when all are out.
  bool flush_without_interrupts() {
    on_tx_interrupt();
    return tx_queue_.empty() && (regs_.tsr & kAllMailboxesEmpty) == kAllMailboxesEmpty;
  }

 private:
  static constexpr std::uint32_t kAllMailboxesEmpty = 7u << can::kTsrEmpty0;
  static constexpr std::uint32_t kRequestCompleteBits = (1u << 0) | (1u << 8) | (1u << 16);

  bool wait_for(std::uint32_t mask, std::uint32_t value, std::uint32_t budget) const {
    for (std::uint32_t i = 0; i < budget; ++i) {
      if ((regs_.msr & mask) == value) return true;
    }
    return (regs_.msr & mask) == value;
  }

  /// Writes f into the lowest mailbox in `empty` (TMEx bits) and returns the mask without it.
  std::uint32_t write_mailbox(std::uint32_t empty, const hal::CanFrame& f) {
    unsigned i = 0;
    while (i < 3 && !(empty & (1u << (can::kTsrEmpty0 + i)))) ++i;
    if (i == 3) return 0u;
    CanTxMailbox& m = regs_.tx[i];
    m.tdtr = f.dlc;
    m.tdlr = data_word(f, 0);
    m.tdhr = data_word(f, 4);
    m.tir = id_register(f) | can::kIdRequest;
    return empty & ~(1u << (can::kTsrEmpty0 + i));
  }

  // Called with the CAN interrupts unable to preempt (in the SCE ISR, or under InterruptLock).
  void track_bus_state(std::uint32_t esr) {
    const bool off = (esr & can::kEsrBusOff) != 0u;
    if (off && !bus_off_) {
      bus_off_ = true;
      bump(bus_off_events_);
      abort_pending();  // never send stale commands once the bus is back
    } else if (!off && bus_off_ && !recovery_pending_) {
      bus_off_ = false;
      bump(bus_off_recoveries_);
    }
    if (recovery_pending_ && (regs_.msr & can::kMsrInitAck)) {
      regs_.mcr = regs_.mcr & ~can::kMcrInitRequest;  // leaving init starts the recovery sequence
      recovery_pending_ = false;
    }
  }

  hal::CanTxResult dropped(hal::CanTxResult r) {
    bump(tx_dropped_);
    return r;
  }

  // Each counter has one writer context at a time; relaxed loads and stores suffice.
  static void bump(std::atomic<std::uint32_t>& c) {
    c.store(c.load(std::memory_order_relaxed) + 1u, std::memory_order_relaxed);
  }

  Can& regs_;
  const Clock& clock_;
  SpscRing<hal::CanRxFrame, RxCapacity> rx_ring_{};  // RX0 ISR -> task
  SpscRing<hal::CanFrame, TxCapacity> tx_queue_{};   // task -> TX ISR
  bool automatic_recovery_ = true;
  bool bus_off_ = false;
  bool recovery_pending_ = false;
  std::atomic<std::uint32_t> tx_frames_{0};
  std::atomic<std::uint32_t> tx_dropped_{0};
  std::atomic<std::uint32_t> rx_frames_{0};
  std::atomic<std::uint32_t> rx_overruns_{0};
  std::atomic<std::uint32_t> error_frames_{0};
  std::atomic<std::uint32_t> bus_off_events_{0};
  std::atomic<std::uint32_t> bus_off_recoveries_{0};
};

static_assert(hal::CanBus<BxCan<hal::ManualClock>>);

}  // namespace diffbot::board::f446
