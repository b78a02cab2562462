// bench_nodes sim_time.hpp: the scaled time base and the timestamp mapping of ScaledTimeBus.

#include "diffbot/bench/sim_time.hpp"

#include <deque>

#include <gtest/gtest.h>

#include "diffbot/bench/node_cli.hpp"

namespace diffbot::tools {
namespace {

/// A CanBus that hands out queued frames.
struct QueueBus {
  std::deque<hal::CanRxFrame> rx;
  hal::CanTxResult send(const hal::CanFrame&) { return hal::CanTxResult::kQueued; }
  bool receive(hal::CanRxFrame& out) {
    if (rx.empty()) return false;
    out = rx.front();
    rx.pop_front();
    return true;
  }
  bool set_filters(const hal::CanFilter*, std::size_t) { return true; }
  [[nodiscard]] hal::CanBusState state() const { return hal::CanBusState::kErrorActive; }
  [[nodiscard]] hal::CanCounters counters() const { return {}; }
  void recover() {}
};
static_assert(hal::CanBus<ScaledTimeBus<QueueBus>>);

TEST(ScaledTime, RealTimeIsTheIdentity) {
  const ScaledTime t(1.0);
  EXPECT_EQ(t.to_sim(123456789u), 123456789u);
  EXPECT_EQ(t.to_wall(987654321u), 987654321u);
}

TEST(ScaledTime, SlowMotionStretchesWallTime) {
  const ScaledTime t(0.4);
  EXPECT_EQ(t.to_wall(10000u), 25000u);  // a 10 ms period lasts 25 ms
  EXPECT_EQ(t.to_sim(25000u), 10000u);
  EXPECT_EQ(t.to_sim(t.to_wall(3'600'000'000u)), 3'600'000'000u);
}

TEST(ScaledTime, ScalesOutsideTheRangeMeanRealTime) {
  EXPECT_EQ(ScaledTime(0.0).scale(), 1.0);
  EXPECT_EQ(ScaledTime(2.0).scale(), 1.0);
}

TEST(ScaledTimeBus, ReceiveTimestampsAreInSimulatedTime) {
  QueueBus q;
  q.rx.push_back({hal::CanFrame{}, 50000});
  ScaledTimeBus<QueueBus> bus(q, ScaledTime(0.5));
  hal::CanRxFrame rx;
  ASSERT_TRUE(bus.receive(rx));
  EXPECT_EQ(rx.timestamp_us, 25000u);
  EXPECT_FALSE(bus.receive(rx));
}

TEST(AlignedRelease, IsTheNextMultipleOfThePeriodPlusThePhase) {
  EXPECT_EQ(aligned_release(1'000'500, 10000, 2000, 1000), 1'002'000u);
  EXPECT_EQ(aligned_release(1'001'500, 10000, 2000, 1000), 1'012'000u);  // less than the lead time left
  EXPECT_EQ(aligned_release(1'000'000, 10000, 0, 1000), 1'010'000u);
  EXPECT_EQ(aligned_release(999'000, 1000, 0, 1000), 1'000'000u);
}

TEST(ReleaseStats, CountsLateAndMissedReleases) {
  ReleaseStats s;
  s.record(200, 50, 0);
  s.record(1500, 80, 0);
  s.record(6000, 9000, 2);
  EXPECT_EQ(s.releases(), 3u);
  EXPECT_EQ(s.missed(), 2u);
  EXPECT_EQ(s.late_1ms(), 2u);
  EXPECT_EQ(s.late_5ms(), 1u);
  EXPECT_EQ(s.max_lateness_us(), 6000u);
  EXPECT_EQ(s.max_busy_us(), 9000u);
  EXPECT_NE(s.summary().find("releases 3, missed 2"), std::string::npos);
}

}  // namespace
}  // namespace diffbot::tools
