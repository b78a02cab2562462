// The synchronous period of a board's loop (board/control_loop.hpp, run_sync_period): with a scripted task,
// release timer, clock and waiter, then with the real control task and its drives over a virtual bus.
#include "diffbot/board/control_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "diffbot/app/control_task.hpp"
#include "diffbot/app/native_drives.hpp"
#include "diffbot/hal/virtual_can.hpp"

namespace diffbot::board {
namespace {

constexpr std::uint64_t kNever = std::numeric_limits<std::uint64_t>::max();
constexpr std::uint64_t kPeriodUs = 10000;
constexpr std::uint32_t kDeadlineUs = 1500;

struct FakeClock {
  std::uint64_t now = 0;
  [[nodiscard]] std::uint64_t now_us() const { return now; }
};

/// TIM6: the next release is pending once the clock reaches it.
struct FakeTimer {
  const FakeClock& clock;
  std::uint64_t next_release_us = kPeriodUs;
  [[nodiscard]] bool release_pending() const { return clock.now >= next_release_us; }
};

/// Plays the control task: the computation is due once both wheels' feedback of the cycle is in
/// (`feedback_at_us`) or the deadline after the Sync has passed, as ControlTask::poll() decides. A tick
/// takes `tick_cost_us` of the clock.
struct FakeTask {
  FakeClock& clock;
  std::uint64_t feedback_at_us = kNever;
  std::uint64_t tick_cost_us = 50;
  bool healthy_after_tick = true;

  std::vector<std::uint64_t> begun{};   ///< begin_period() times
  std::vector<std::uint64_t> polled{};  ///< poll() times
  std::vector<std::uint64_t> due{};     ///< poll() times that returned true
  std::vector<std::uint64_t> ticked{};  ///< tick() times
  int ticks_without_open_cycle = 0;
  int polls_after_due = 0;
  int overruns = 0;

  void begin_period(std::uint64_t now_us) {
    begun.push_back(now_us);
    sync_us_ = now_us;
    open_ = true;
    due_ = false;
  }
  bool poll(std::uint64_t now_us) {
    polled.push_back(now_us);
    if (due_) ++polls_after_due;
    if (!open_) return false;
    due_ = now_us >= feedback_at_us || now_us - sync_us_ >= kDeadlineUs;
    if (due_) due.push_back(now_us);
    return due_;
  }
  void tick(std::uint64_t now_us) {
    ticked.push_back(now_us);
    if (!open_ || !due_) ++ticks_without_open_cycle;
    open_ = false;
    healthy_ = healthy_after_tick;
    clock.now += tick_cost_us;
  }
  [[nodiscard]] bool healthy() const { return healthy_; }
  void report_overrun() { ++overruns; }
  [[nodiscard]] bool sync() const { return true; }
  [[nodiscard]] std::uint32_t sync_deadline_us() const { return kDeadlineUs; }

  // Public, so the struct stays an aggregate.
  std::uint64_t sync_us_ = 0;
  bool open_ = false;
  bool due_ = false;
  bool healthy_ = false;
};
static_assert(SyncPeriodTask<FakeTask>);

/// Plays WFI: wakes at the next frame's arrival (CAN1 RX0) or at the deadline (the TIM2 compare),
/// whichever comes first; returns at once when the deadline has passed.
struct FakeWaiter {
  FakeClock& clock;
  std::vector<std::uint64_t> frames_at{};  ///< arrivals of any frames, sorted

  int waits = 0;
  int frame_wakes = 0;
  int compare_wakes = 0;
  std::vector<std::uint64_t> deadlines{};

  void wait_until(std::uint64_t deadline_us) {
    ++waits;
    deadlines.push_back(deadline_us);
    if (waits > 1000) {  // a loop that never ends: stop it at the deadline
      ADD_FAILURE() << "waited more than 1000 times in one period";
      clock.now = std::max(clock.now, deadline_us);
      return;
    }
    const auto next = std::upper_bound(frames_at.begin(), frames_at.end(), clock.now);
    if (next != frames_at.end() && *next < deadline_us) {
      clock.now = *next;
      ++frame_wakes;
    } else if (clock.now < deadline_us) {
      clock.now = deadline_us;
      ++compare_wakes;
    }
  }
};

/// One task, clock, timer and waiter; each period starts at its release.
struct Loop {
  FakeClock clock{};
  FakeTask task{clock};
  FakeTimer timer{clock};
  FakeWaiter waiter{clock};

  PeriodResult period_at(std::uint64_t release_us) {
    clock.now = release_us;
    timer.next_release_us = release_us + kPeriodUs;
    return run_sync_period(task, timer, clock, waiter);
  }
};

TEST(BoardLoopSync, ComputesAsSoonAsPollSaysDueBeforeTheDeadline) {
  Loop l;
  // A reference frame, then the right wheel's feedback, then the left wheel's: the cycle is complete at
  // the third frame.
  l.waiter.frames_at = {20300, 20450, 20600};
  l.task.feedback_at_us = 20600;
  const PeriodResult r = l.period_at(20000);
  ASSERT_EQ(l.task.begun.size(), 1u);
  EXPECT_EQ(l.task.begun[0], 20000u) << "the Sync goes out at the release";
  ASSERT_EQ(l.task.ticked.size(), 1u);
  EXPECT_EQ(l.task.ticked[0], 20600u) << "ticks at the poll that said due, with its time";
  EXPECT_EQ(l.task.polled, (std::vector<std::uint64_t>{20000, 20300, 20450, 20600}))
      << "polls at the release and after every wake-up";
  EXPECT_EQ(l.waiter.frame_wakes, 3);
  EXPECT_EQ(l.waiter.compare_wakes, 0) << "never waits for the deadline once the feedback is in";
  for (const std::uint64_t d : l.waiter.deadlines) EXPECT_EQ(d, 20000u + kDeadlineUs);
  EXPECT_FALSE(r.late);
  EXPECT_TRUE(r.feed_watchdog);
}

TEST(BoardLoopSync, FeedbackAlreadyInAtTheFirstPollComputesWithoutSleeping) {
  Loop l;
  l.task.feedback_at_us = 0;
  const PeriodResult r = l.period_at(30000);
  EXPECT_EQ(l.waiter.waits, 0);
  ASSERT_EQ(l.task.ticked.size(), 1u);
  EXPECT_EQ(l.task.ticked[0], 30000u);
  EXPECT_TRUE(r.feed_watchdog);
}

TEST(BoardLoopSync, ComputesAtTheDeadlineWhenTheFeedbackNeverComes) {
  Loop l;
  l.waiter.frames_at = {40300};  // one wheel only: the cycle never completes
  const PeriodResult r = l.period_at(40000);
  ASSERT_EQ(l.task.ticked.size(), 1u);
  EXPECT_EQ(l.task.ticked[0], 40000u + kDeadlineUs);
  EXPECT_EQ(l.waiter.frame_wakes, 1);
  EXPECT_EQ(l.waiter.compare_wakes, 1) << "the deadline compare woke the loop";
  EXPECT_EQ(l.task.polled.back(), 40000u + kDeadlineUs);
  EXPECT_FALSE(r.late) << "computing at the deadline is on time";
  EXPECT_TRUE(r.feed_watchdog);
}

TEST(BoardLoopSync, ComputesAtTheDeadlineOnASilentBus) {
  Loop l;
  const PeriodResult r = l.period_at(50000);
  EXPECT_EQ(l.waiter.waits, 1);
  EXPECT_EQ(l.waiter.compare_wakes, 1);
  EXPECT_EQ(l.task.polled, (std::vector<std::uint64_t>{50000, 50000u + kDeadlineUs}));
  ASSERT_EQ(l.task.ticked.size(), 1u);
  EXPECT_EQ(l.task.ticked[0], 50000u + kDeadlineUs);
  EXPECT_TRUE(r.feed_watchdog);
}

TEST(BoardLoopSync, AWakeUpAfterTheReleaseCountsTheDeadlineFromTheRelease) {
  // A Linux process (diffbot-fw) wakes 400 us after its timer's release: the Sync carries the release and
  // the deadline counts from it, not from the wake-up.
  Loop l;
  l.clock.now = 60400;
  const std::uint64_t due = await_sync_due(l.task, l.clock, l.waiter, 60000);
  ASSERT_EQ(l.task.begun.size(), 1u);
  EXPECT_EQ(l.task.begun[0], 60000u);
  EXPECT_EQ(l.task.polled.front(), 60400u) << "the first poll is at the wake-up";
  for (const std::uint64_t d : l.waiter.deadlines) EXPECT_EQ(d, 60000u + kDeadlineUs);
  EXPECT_EQ(due, 60000u + kDeadlineUs);
}

TEST(BoardLoopSync, ReportsAnOverrunWhenTheNextReleaseIsPendingAfterTheTick) {
  Loop l;
  l.task.tick_cost_us = kPeriodUs - kDeadlineUs - 1;  // ends 1 us before the next release
  const PeriodResult on_time = l.period_at(0);
  EXPECT_FALSE(on_time.late);
  EXPECT_TRUE(on_time.feed_watchdog);
  EXPECT_EQ(l.task.overruns, 0);

  l.task.tick_cost_us = kPeriodUs - kDeadlineUs;  // ends at the next release
  const PeriodResult late = l.period_at(kPeriodUs);
  EXPECT_TRUE(late.late);
  EXPECT_FALSE(late.feed_watchdog) << "a late tick never feeds the watchdog";
  EXPECT_EQ(l.task.overruns, 1);
  EXPECT_EQ(l.task.ticked.size(), 2u) << "a late period still ticks once, and only once";
}

TEST(BoardLoopSync, NeverTicksTwicePerPeriod) {
  Loop l;
  struct Case {
    std::vector<std::uint64_t> frames;  ///< relative to the release
    std::uint64_t feedback_at;          ///< relative to the release, kNever: not this cycle
  };
  const std::vector<Case> cases = {
      {{300, 600}, 600},
      {{}, kNever},
      {{}, 0},
      {{300, 350, 900, 1400, 1499}, kNever},
      {{1499}, 1499},
      {{100, 200, 300, 400, 500, 600, 700, 800}, 450},  // due between two frames: at the next wake-up
  };
  std::uint64_t release = 0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    l.waiter.frames_at.clear();
    for (const std::uint64_t f : c.frames) l.waiter.frames_at.push_back(release + f);
    l.task.feedback_at_us = c.feedback_at == kNever ? kNever : release + c.feedback_at;
    (void)l.period_at(release);
    EXPECT_EQ(l.task.begun.size(), k + 1) << "case " << k;
    EXPECT_EQ(l.task.ticked.size(), k + 1) << "case " << k;
    EXPECT_EQ(l.task.due.size(), k + 1) << "case " << k << ": poll said due once";
    EXPECT_LE(l.task.ticked.back(), release + kDeadlineUs) << "case " << k << ": never after the deadline";
    EXPECT_EQ(l.task.ticked.back(), l.task.due.back()) << "case " << k;
    release += kPeriodUs;
  }
  EXPECT_EQ(l.task.ticks_without_open_cycle, 0) << "every tick follows a begin_period() and a due poll";
  EXPECT_EQ(l.task.polls_after_due, 0) << "no poll after the one that said due";
}

TEST(BoardLoopSync, FeedsTheWatchdogOnlyWhenHealthyAndOnTime) {
  Loop l;
  l.task.feedback_at_us = 0;
  l.task.healthy_after_tick = true;
  EXPECT_TRUE(l.period_at(0).feed_watchdog);

  l.task.healthy_after_tick = false;
  const PeriodResult unhealthy = l.period_at(kPeriodUs);
  EXPECT_FALSE(unhealthy.late);
  EXPECT_FALSE(unhealthy.feed_watchdog) << "an unhealthy tick never feeds the watchdog";

  l.task.healthy_after_tick = true;
  l.task.tick_cost_us = kPeriodUs;
  const PeriodResult late = l.period_at(2 * kPeriodUs);
  EXPECT_TRUE(late.late);
  EXPECT_FALSE(late.feed_watchdog) << "healthy but late: no feed";

  l.task.tick_cost_us = 50;
  EXPECT_TRUE(l.period_at(3 * kPeriodUs).feed_watchdog);
}

// ---- With the real control task, its drives and a virtual bus ----------------------------------------

using Drives = app::NativeDrives<hal::VirtualCanPort>;
using Task = app::ControlTask<hal::VirtualCanPort, Drives>;
using Bound = BoundTask<Task, hal::VirtualCanPort, Drives>;
static_assert(SyncPeriodTask<Bound>);

/// WFI on the virtual bus: each wake-up advances the clock by up to 100 us (never past the deadline); the
/// motor driver on the peer port answers every Sync it has received with both wheels' feedback carrying
/// the Sync's counter, unless it is silent.
struct BusWaiter {
  hal::ManualClock& clock;
  hal::VirtualCanPort& peer;
  bool drives_answer = true;
  protocol::NodeIds ids{};
  std::uint16_t encoder = 0;
  int syncs = 0;

  void wait_until(std::uint64_t deadline_us) {
    const std::uint64_t now = clock.now_us();
    if (now < deadline_us) clock.advance(std::min<std::uint64_t>(100, deadline_us - now));
    hal::CanRxFrame rx;
    while (peer.receive(rx)) {
      if (protocol::identify(rx.frame.id, ids) != protocol::MessageKind::kSync) continue;
      ++syncs;
      if (drives_answer) answer(protocol::frame_counter(rx.frame));
    }
  }

  void answer(std::uint8_t cycle) {
    for (int j = 0; j < 2; ++j) {
      protocol::MotorFeedback fb;
      fb.wheel = j == 0 ? protocol::Wheel::kRight : protocol::Wheel::kLeft;
      fb.wheel_speed = 1.0f;
      fb.encoder_count = encoder;
      fb.enabled = true;
      hal::CanFrame f;
      ASSERT_EQ(protocol::encode(fb, cycle, ids, f), protocol::EncodeStatus::kOk);
      ASSERT_EQ(peer.send(f), hal::CanTxResult::kQueued);
    }
    encoder = static_cast<std::uint16_t>(encoder + 400);
  }
};

struct TaskRig {
  TaskRig() : bus(clock, hal::VirtualCanFaults{}, 1), fw(bus.attach("controller")), peer(bus.attach("peer")) {
    EXPECT_TRUE(drives.configure(ids, app::TaskConfig<>{}.e2e));
    EXPECT_TRUE(task.configure(app::TaskConfig<>{}));
  }

  /// One synchronous period at the next release; returns when the tick ended, relative to the release.
  std::uint64_t period(PeriodResult& result) {
    const std::uint64_t release = kPeriodUs * (++periods);
    clock.set(release);
    timer.next_release_us = release + kPeriodUs;
    result = run_sync_period(bound, timer, clock, waiter);
    return clock.now_us() - release;
  }

  /// The release timer on the rig's clock.
  struct Timer {
    const hal::ManualClock& clock;
    std::uint64_t next_release_us = 0;
    [[nodiscard]] bool release_pending() const { return clock.now_us() >= next_release_us; }
  };

  hal::ManualClock clock;
  hal::VirtualCanBus bus;
  hal::VirtualCanPort& fw;
  hal::VirtualCanPort& peer;
  protocol::NodeIds ids{};
  Drives drives{fw};
  Task task;
  Bound bound{task, fw, drives};
  Timer timer{clock};
  BusWaiter waiter{clock, peer};
  std::uint64_t periods = 0;
};

TEST(BoardLoopSync, RealTaskComputesOnceBothWheelsAnsweredTheSync) {
  TaskRig r;
  ASSERT_TRUE(r.bound.sync()) << "the synchronous cycle is the default";
  EXPECT_EQ(r.bound.sync_deadline_us(), kDeadlineUs);
  for (int k = 0; k < 20; ++k) {
    PeriodResult p;
    const std::uint64_t at = r.period(p);
    // The Sync takes 300 us to the drives, the feedback 300 us back.
    EXPECT_EQ(at, 600u) << "period " << k;
    EXPECT_TRUE(r.task.status().measured) << "period " << k;
    EXPECT_FALSE(r.task.status().late) << "period " << k;
    EXPECT_FALSE(p.late);
    EXPECT_TRUE(p.feed_watchdog) << "period " << k;
  }
  EXPECT_EQ(r.waiter.syncs, 20) << "one Sync per period";
  EXPECT_EQ(r.task.counters().ticks, 20u) << "one tick per period";
}

TEST(BoardLoopSync, RealTaskComputesAtTheDeadlineWhenTheDrivesAreSilent) {
  TaskRig r;
  PeriodResult p;
  (void)r.period(p);  // a measured period first
  ASSERT_TRUE(r.task.status().measured);
  r.waiter.drives_answer = false;
  const std::uint64_t at = r.period(p);
  EXPECT_EQ(at, kDeadlineUs);
  EXPECT_FALSE(r.task.status().measured);
  EXPECT_TRUE(r.task.status().late) << "released by the deadline without the cycle's samples";
  EXPECT_FALSE(p.late) << "on time for the release timer";
  EXPECT_EQ(r.waiter.syncs, 2);
  EXPECT_EQ(r.task.counters().ticks, 2u);
}

}  // namespace
}  // namespace diffbot::board
