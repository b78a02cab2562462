#include "diffbot/vision/frame_pairer.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace diffbot::vision {
namespace {

struct Log {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> pairs;
  std::vector<std::pair<Side, std::uint64_t>> released;
};

void feed(FramePairer& p, Side side, std::uint64_t t, Log& log) {
  static int handle = 0;
  const PairerOutcome o = p.offer(side, {t, handle++});
  if (o.paired()) log.pairs.emplace_back(o.left->t_us, o.right->t_us);
  EXPECT_EQ(o.left.has_value(), o.right.has_value());
  for (const auto& r : o.released)
    if (r) log.released.emplace_back(r->side, r->frame.t_us);
}

TEST(FramePairer, InterleavedCamerasWithinTheSkewAllPair) {
  FramePairer p(5000);
  Log log;
  for (std::uint64_t k = 0; k < 10; ++k) {
    feed(p, Side::kLeft, 1000000 + k * 33333, log);
    feed(p, Side::kRight, 1000000 + k * 33333 + 3000, log);
  }
  ASSERT_EQ(log.pairs.size(), 10U);
  for (const auto& [l, r] : log.pairs) EXPECT_EQ(r - l, 3000U);
  EXPECT_TRUE(log.released.empty());
  EXPECT_EQ(p.pairs(), 10U);
  EXPECT_EQ(p.unpaired(), 0U);
}

TEST(FramePairer, AFrameWhosePartnerWasLostIsDroppedAndCounted) {
  FramePairer p(5000);
  Log log;
  feed(p, Side::kLeft, 0, log);
  feed(p, Side::kRight, 1000, log);   // pair 1
  feed(p, Side::kLeft, 33000, log);   // its right frame never arrives
  feed(p, Side::kLeft, 66000, log);   // supersedes it
  feed(p, Side::kRight, 67000, log);  // pair 2
  ASSERT_EQ(log.pairs.size(), 2U);
  EXPECT_EQ(log.pairs[1], std::make_pair(std::uint64_t{66000}, std::uint64_t{67000}));
  ASSERT_EQ(log.released.size(), 1U);
  EXPECT_EQ(log.released[0], std::make_pair(Side::kLeft, std::uint64_t{33000}));
  EXPECT_EQ(p.unpaired(), 1U);
}

TEST(FramePairer, FramesFartherApartThanTheSkewNeverPairAndTheOlderGoes) {
  FramePairer p(5000);
  Log log;
  feed(p, Side::kLeft, 100000, log);
  feed(p, Side::kRight, 110000, log);  // 10 ms after: the left one can no longer find a partner
  EXPECT_TRUE(log.pairs.empty());
  ASSERT_EQ(log.released.size(), 1U);
  EXPECT_EQ(log.released[0], std::make_pair(Side::kLeft, std::uint64_t{100000}));
  feed(p, Side::kLeft, 90000, log);  // older than the waiting right frame by more than the skew
  ASSERT_EQ(log.released.size(), 2U);
  EXPECT_EQ(log.released[1], std::make_pair(Side::kLeft, std::uint64_t{90000}));
  feed(p, Side::kLeft, 114000, log);  // within 5 ms of 110000
  ASSERT_EQ(log.pairs.size(), 1U);
  EXPECT_EQ(log.pairs[0], std::make_pair(std::uint64_t{114000}, std::uint64_t{110000}));
  EXPECT_EQ(p.unpaired(), 2U);
  EXPECT_FALSE(p.waiting(Side::kLeft));
  EXPECT_FALSE(p.waiting(Side::kRight));
}

TEST(FramePairer, SkewExactlyAtTheLimitPairs) {
  FramePairer p(5000);
  Log log;
  feed(p, Side::kRight, 20000, log);
  feed(p, Side::kLeft, 25000, log);
  EXPECT_EQ(log.pairs.size(), 1U);
  feed(p, Side::kRight, 40000, log);
  feed(p, Side::kLeft, 45001, log);
  EXPECT_EQ(log.pairs.size(), 1U);
  EXPECT_EQ(p.unpaired(), 1U);
  EXPECT_TRUE(p.waiting(Side::kLeft));
}

TEST(FramePairer, OneCameraAtTwiceTheRateLeavesEveryOtherFrameUnpaired) {
  FramePairer p(4000);
  Log log;
  for (std::uint64_t k = 0; k < 20; ++k) {
    feed(p, Side::kLeft, k * 16667, log);
    if (k % 2 == 1) feed(p, Side::kRight, k * 16667 + 1000, log);
  }
  EXPECT_EQ(log.pairs.size(), 10U);
  EXPECT_EQ(p.unpaired(), 10U);
  for (const auto& r : log.released) EXPECT_EQ(r.first, Side::kLeft);
}

}  // namespace
}  // namespace diffbot::vision
