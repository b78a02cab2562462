#include "diffbot/protocol/e2e.hpp"

#include <gtest/gtest.h>

#include "diffbot/protocol/checked_receive.hpp"
#include "diffbot/protocol/messages.hpp"

namespace diffbot::protocol {
namespace {

E2eReceiver receiver(std::uint8_t max_delta) {
  E2eReceiver r;
  EXPECT_TRUE(r.configure(E2eConfig{max_delta}));
  return r;
}

TEST(AliveCounter, CountsUpAndWrapsFifteenToZero) {
  AliveCounter c;
  for (int i = 0; i < 16; ++i) EXPECT_EQ(c.next(), i);
  EXPECT_EQ(c.next(), 0);
  c.reset(15);
  EXPECT_EQ(c.next(), 15);
  EXPECT_EQ(c.peek(), 0);
  c.reset(0x1F);  // only the low nibble is kept
  EXPECT_EQ(c.peek(), 15);
}

TEST(E2eReceiver, RefusesInvalidMaxDelta) {
  E2eReceiver r;
  EXPECT_FALSE(r.configure(E2eConfig{0}));
  EXPECT_FALSE(r.configure(E2eConfig{15}));
  EXPECT_TRUE(r.configure(E2eConfig{14}));
  EXPECT_FALSE(r.configure(E2eConfig{0}));
  EXPECT_EQ(r.config().max_delta_counter, 14);  // the valid one is kept
}

TEST(E2eReceiver, FirstFrameIsInitialThenConsecutiveFramesAreOk) {
  E2eReceiver r = receiver(2);
  EXPECT_EQ(r.on_frame(5, true), E2eStatus::kInitial);
  EXPECT_EQ(r.on_frame(6, true), E2eStatus::kOk);
  EXPECT_EQ(r.on_frame(7, true), E2eStatus::kOk);
  EXPECT_TRUE(r.synchronised());
  EXPECT_EQ(r.last_counter(), 7);
}

TEST(E2eReceiver, CounterWrapFifteenToZeroIsOk) {
  E2eReceiver r = receiver(1);
  EXPECT_EQ(r.on_frame(14, true), E2eStatus::kInitial);
  EXPECT_EQ(r.on_frame(15, true), E2eStatus::kOk);
  EXPECT_EQ(r.on_frame(0, true), E2eStatus::kOk);
  EXPECT_EQ(r.on_frame(1, true), E2eStatus::kOk);
}

TEST(E2eReceiver, SameCounterIsRepeatedAndNotUsable) {
  E2eReceiver r = receiver(2);
  (void)r.on_frame(3, true);
  EXPECT_EQ(r.on_frame(3, true), E2eStatus::kRepeated);
  EXPECT_FALSE(e2e_usable(E2eStatus::kRepeated));
  EXPECT_EQ(r.on_frame(4, true), E2eStatus::kOk);  // the repeat did not move the reference
}

TEST(E2eReceiver, GapUpToMaxDeltaIsSomeLostAndCountsLostFrames) {
  E2eReceiver r = receiver(3);
  (void)r.on_frame(0, true);
  EXPECT_EQ(r.on_frame(2, true), E2eStatus::kOkSomeLost);  // one lost
  EXPECT_EQ(r.on_frame(5, true), E2eStatus::kOkSomeLost);  // two lost
  EXPECT_EQ(r.lost_frames(), 3u);
  EXPECT_TRUE(e2e_usable(E2eStatus::kOkSomeLost));
  EXPECT_EQ(r.on_frame(15, true), E2eStatus::kWrongSequence);  // step 10 > 3
}

TEST(E2eReceiver, SomeLostAcrossTheWrap) {
  E2eReceiver r = receiver(2);
  (void)r.on_frame(15, true);
  EXPECT_EQ(r.on_frame(1, true), E2eStatus::kOkSomeLost);  // 15 -> (0 lost) -> 1
}

TEST(E2eReceiver, JumpBeyondMaxDeltaIsWrongSequenceAndResynchronises) {
  E2eReceiver r = receiver(2);
  (void)r.on_frame(0, true);
  EXPECT_EQ(r.on_frame(9, true), E2eStatus::kWrongSequence);
  EXPECT_FALSE(e2e_usable(E2eStatus::kWrongSequence));
  EXPECT_EQ(r.on_frame(10, true), E2eStatus::kOk);  // resynchronised on 9
}

TEST(E2eReceiver, OneStepBackIsWrongSequence) {
  E2eReceiver r = receiver(14);
  (void)r.on_frame(4, true);
  EXPECT_EQ(r.on_frame(3, true), E2eStatus::kWrongSequence);  // step 15 is never accepted
}

TEST(E2eReceiver, MaxDeltaOneAcceptsNoLoss) {
  E2eReceiver r = receiver(1);
  (void)r.on_frame(0, true);
  EXPECT_EQ(r.on_frame(2, true), E2eStatus::kWrongSequence);
}

TEST(E2eReceiver, WrongCrcIsReportedAndLeavesStateUnchanged) {
  E2eReceiver r = receiver(2);
  EXPECT_EQ(r.on_frame(7, false), E2eStatus::kWrongCrc);
  EXPECT_FALSE(r.synchronised());  // a corrupted frame does not synchronise
  (void)r.on_frame(1, true);
  EXPECT_EQ(r.on_frame(9, false), E2eStatus::kWrongCrc);
  EXPECT_EQ(r.on_frame(2, true), E2eStatus::kOk);  // its counter was ignored
  EXPECT_FALSE(e2e_usable(E2eStatus::kWrongCrc));
}

TEST(E2eReceiver, TickWithoutFrameIsNoNewData) {
  E2eReceiver r = receiver(2);
  EXPECT_EQ(r.on_tick(), E2eStatus::kNoNewData);
  (void)r.on_frame(0, true);
  EXPECT_EQ(r.on_tick(), E2eStatus::kInitial);
  EXPECT_EQ(r.on_tick(), E2eStatus::kNoNewData);
  EXPECT_EQ(r.on_tick(), E2eStatus::kNoNewData);
  EXPECT_EQ(r.ticks_without_usable(), 2u);
  (void)r.on_frame(1, true);
  EXPECT_EQ(r.on_tick(), E2eStatus::kOk);
  EXPECT_EQ(r.ticks_without_usable(), 0u);
  EXPECT_EQ(r.counters()[E2eStatus::kNoNewData], 3u);
}

TEST(E2eReceiver, TickReportsTheLastUsableFrameOfTheTick) {
  E2eReceiver r = receiver(2);
  (void)r.on_frame(0, true);
  (void)r.on_tick();
  (void)r.on_frame(1, true);   // ok
  (void)r.on_frame(1, true);   // repeated
  (void)r.on_frame(5, false);  // wrong crc
  EXPECT_EQ(r.on_tick(), E2eStatus::kOk);
  (void)r.on_frame(1, true);  // only a repeat this tick
  EXPECT_EQ(r.on_tick(), E2eStatus::kRepeated);
  EXPECT_EQ(r.ticks_without_usable(), 1u);
}

TEST(E2eReceiver, ThirtyHertzStreamSeenAtHundredHertz) {
  // Frames every 3rd or 4th tick: usable on those ticks, no new data in between, never a sequence error.
  E2eReceiver r = receiver(2);
  AliveCounter sender;
  int usable = 0;
  int no_data = 0;
  for (int tick = 0; tick < 300; ++tick) {
    if ((tick * 30) / 100 != ((tick + 1) * 30) / 100) {
      const E2eStatus s = r.on_frame(sender.next(), true);
      ASSERT_TRUE(e2e_usable(s)) << tick;
    }
    const E2eStatus t = r.on_tick();
    usable += e2e_usable(t) ? 1 : 0;
    no_data += t == E2eStatus::kNoNewData ? 1 : 0;
  }
  EXPECT_EQ(usable, 90);
  EXPECT_EQ(no_data, 210);
  EXPECT_EQ(r.counters()[E2eStatus::kWrongSequence], 0u);
}

TEST(E2eReceiver, ResetWaitsForAFirstFrameAgainAndKeepsCounters) {
  E2eReceiver r = receiver(2);
  (void)r.on_frame(0, true);
  (void)r.on_frame(1, true);
  r.reset();
  EXPECT_FALSE(r.synchronised());
  EXPECT_EQ(r.on_frame(9, true), E2eStatus::kInitial);
  EXPECT_EQ(r.counters()[E2eStatus::kInitial], 2u);
  EXPECT_EQ(r.counters()[E2eStatus::kOk], 1u);
}

TEST(E2eReceiver, CountsEveryStatus) {
  E2eReceiver r = receiver(2);
  (void)r.on_frame(0, true);   // initial
  (void)r.on_frame(1, true);   // ok
  (void)r.on_frame(1, true);   // repeated
  (void)r.on_frame(3, true);   // some lost
  (void)r.on_frame(12, true);  // wrong sequence
  (void)r.on_frame(0, false);  // wrong crc
  (void)r.on_tick();           // frames arrived: not counted again
  (void)r.on_tick();           // no new data
  const E2eCounters& c = r.counters();
  for (std::size_t i = 0; i < kE2eStatusCount; ++i) {
    EXPECT_EQ(c.counts()[i], 1u) << to_string(static_cast<E2eStatus>(i));
  }
  EXPECT_EQ(c.total(), 7u);
  EXPECT_EQ(c.not_ok(), 6u);
}

TEST(E2eReceiver, OnlyTheLowNibbleOfTheCounterIsUsed) {
  E2eReceiver r = receiver(2);
  (void)r.on_frame(0x13, true);  // = 3
  EXPECT_EQ(r.on_frame(4, true), E2eStatus::kOk);
}

// ---- The SYNC stream, as a driver checks it: encoded by the controller, decoded and sequence-checked.

hal::CanFrame sync_frame(std::uint8_t cycle) {
  hal::CanFrame f;
  EXPECT_EQ(encode(Sync{}, static_cast<std::uint8_t>(cycle & kAliveCounterMask), NodeIds{}, f),
            EncodeStatus::kOk);
  return f;
}

E2eStatus receive_sync(E2eReceiver& r, const hal::CanFrame& f) {
  Sync m;
  return receive_checked(f, NodeIds{}, r, m).e2e;
}

TEST(SyncStream, InOrderAcrossTheWrapEveryPeriodIsUsable) {
  E2eReceiver r = receiver(2);
  for (std::uint8_t cycle = 0; cycle < 40; ++cycle) {
    const E2eStatus s = receive_sync(r, sync_frame(cycle));
    EXPECT_EQ(s, cycle == 0 ? E2eStatus::kInitial : E2eStatus::kOk) << int{cycle};
    EXPECT_EQ(r.on_tick(), s);
  }
  EXPECT_EQ(r.last_counter(), 39 % 16);
  EXPECT_EQ(r.lost_frames(), 0u);
}

TEST(SyncStream, ALostSyncIsSomeLostAndARepeatedOneIsNotANewPeriod) {
  E2eReceiver r = receiver(2);
  EXPECT_EQ(receive_sync(r, sync_frame(14)), E2eStatus::kInitial);
  EXPECT_EQ(receive_sync(r, sync_frame(15)), E2eStatus::kOk);
  // Cycle 16 (counter 0) never arrives: cycle 17 shows the gap, and its data is still usable.
  EXPECT_EQ(receive_sync(r, sync_frame(17)), E2eStatus::kOkSomeLost);
  EXPECT_TRUE(e2e_usable(E2eStatus::kOkSomeLost));
  EXPECT_EQ(r.lost_frames(), 1u);
  // The same SYNC twice (a retransmission): not usable, the driver must not sample again.
  const hal::CanFrame again = sync_frame(17);
  Sync m;
  const Receipt repeated = receive_checked(again, NodeIds{}, r, m);
  EXPECT_EQ(repeated.e2e, E2eStatus::kRepeated);
  EXPECT_FALSE(repeated.usable);
  EXPECT_TRUE(repeated.stale());
  EXPECT_EQ(receive_sync(r, sync_frame(18)), E2eStatus::kOk);  // the repeat did not move the reference
}

TEST(SyncStream, ACorruptedSyncIsWrongCrcAndLeavesTheSequenceAlone) {
  E2eReceiver r = receiver(2);
  EXPECT_EQ(receive_sync(r, sync_frame(0)), E2eStatus::kInitial);
  hal::CanFrame bad = sync_frame(1);
  bad.data[5] ^= 0x10;
  Sync m;
  const Receipt rejected = receive_checked(bad, NodeIds{}, r, m);
  EXPECT_EQ(rejected.decode, DecodeStatus::kWrongCrc);
  EXPECT_EQ(rejected.e2e, E2eStatus::kWrongCrc);
  EXPECT_FALSE(rejected.usable);
  EXPECT_EQ(receive_sync(r, sync_frame(2)), E2eStatus::kOkSomeLost);  // cycle 1 is lost, as far as it knows
}

TEST(E2eStatus, NamesAreDistinct) {
  for (std::size_t i = 0; i < kE2eStatusCount; ++i) {
    for (std::size_t j = i + 1; j < kE2eStatusCount; ++j) {
      EXPECT_STRNE(to_string(static_cast<E2eStatus>(i)), to_string(static_cast<E2eStatus>(j)));
    }
  }
  EXPECT_STREQ(to_string(static_cast<E2eStatus>(200)), "invalid");
}

}  // namespace
}  // namespace diffbot::protocol
