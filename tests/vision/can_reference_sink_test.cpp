#include "diffbot/vision/can_reference_sink.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace diffbot::vision {
namespace {

// Records what is sent; answers with `result` so that a full transmit buffer can be shown.
struct RecordingBus {
  std::vector<hal::CanFrame> sent;
  hal::CanTxResult result = hal::CanTxResult::kQueued;

  hal::CanTxResult send(const hal::CanFrame& f) {
    if (result == hal::CanTxResult::kQueued) sent.push_back(f);
    return result;
  }
  bool receive(hal::CanRxFrame&) { return false; }
  bool set_filters(const hal::CanFilter*, std::size_t) { return true; }
  [[nodiscard]] hal::CanBusState state() const { return hal::CanBusState::kErrorActive; }
  [[nodiscard]] hal::CanCounters counters() const { return {}; }
  void recover() {}
};
static_assert(hal::CanBus<RecordingBus>);

ReferenceCommand twist(double v, double omega) {
  ReferenceCommand r;
  r.twist.v = v;
  r.twist.omega = omega;
  return r;
}

TEST(CanReferenceSink, EachReferenceIsOneReferenceFrameWithTheNextAliveCounter) {
  RecordingBus bus;
  const protocol::NodeIds ids{};
  CanReferenceSink<RecordingBus> sink(bus, ids);
  ReferenceSink& base = sink;
  base.send(twist(0.2, -0.6));
  base.send(twist(-0.1, 0.25));
  ASSERT_EQ(bus.sent.size(), 2u);
  EXPECT_EQ(sink.sent(), 2u);
  std::uint8_t first = 0, second = 0;
  protocol::Reference a, b;
  ASSERT_EQ(protocol::decode(bus.sent[0], ids, a, first), protocol::DecodeStatus::kOk);
  ASSERT_EQ(protocol::decode(bus.sent[1], ids, b, second), protocol::DecodeStatus::kOk);
  EXPECT_NEAR(a.v, 0.2f, 1e-3f);
  EXPECT_NEAR(a.omega, -0.6f, 1e-3f);
  EXPECT_NEAR(b.v, -0.1f, 1e-3f);
  EXPECT_NEAR(b.omega, 0.25f, 1e-3f);
  EXPECT_EQ(second, static_cast<std::uint8_t>((first + 1) % protocol::kAliveCounterModulo));
}

TEST(CanReferenceSink, AValueTheEncoderRefusesIsCountedAndNothingIsSent) {
  RecordingBus bus;
  CanReferenceSink<RecordingBus> sink(bus, protocol::NodeIds{});
  sink.send(twist(6.0, 0.0));  // beyond +-5 m/s
  sink.send(twist(0.0, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(bus.sent.empty());
  EXPECT_EQ(sink.refused(), 2u);
  EXPECT_EQ(sink.sent(), 0u);
}

TEST(CanReferenceSink, AFrameTheBusDoesNotQueueIsCountedAsDropped) {
  RecordingBus bus;
  bus.result = hal::CanTxResult::kBufferFull;
  CanReferenceSink<RecordingBus> sink(bus, protocol::NodeIds{});
  sink.send(twist(0.2, 0.0));
  EXPECT_EQ(sink.dropped(), 1u);
  EXPECT_EQ(sink.sent(), 0u);
  EXPECT_EQ(sink.refused(), 0u);
}

}  // namespace
}  // namespace diffbot::vision
