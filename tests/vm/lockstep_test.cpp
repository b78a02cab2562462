// bench_nodes lockstep.hpp: the follower's view of the bus and the acknowledgement FIFO, over a socketpair
// (SocketCanBus::adopt), so no CAN support is needed.

#include "lockstep/lockstep.hpp"

#include <linux/can.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace diffbot::tools {
namespace {

/// A socketpair carrying struct can_frame records: one end adopted by the bus, the other written by the test.
class Pair {
 public:
  Pair() {
    int fds[2];
    EXPECT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds), 0);
    peer_ = fds[1];
    bus_.emplace(hal::SocketCanBus::adopt(fds[0], "pair0"));
  }
  ~Pair() { ::close(peer_); }
  hal::SocketCanBus& bus() { return *bus_; }
  void put(const hal::CanFrame& f) {
    can_frame c{};
    c.can_id = f.id;
    c.len = f.dlc;
    std::memcpy(c.data, f.data.data(), 8);
    ASSERT_EQ(::write(peer_, &c, sizeof c), static_cast<ssize_t>(sizeof c));
  }

 private:
  std::optional<hal::SocketCanBus> bus_;
  int peer_ = -1;
};

hal::CanFrame truth_frame(std::uint8_t counter, float x) {
  hal::CanFrame f;
  EXPECT_EQ(protocol::encode(protocol::SimTruthPose{x, -0.5f, 0.25f}, counter, protocol::NodeIds{}, f),
            protocol::EncodeStatus::kOk);
  return f;
}

hal::CanFrame reference_frame(std::uint8_t counter) {
  hal::CanFrame f;
  EXPECT_EQ(protocol::encode(protocol::Reference{0.2f, 0.0f}, counter, protocol::NodeIds{}, f),
            protocol::EncodeStatus::kOk);
  return f;
}

TEST(LockstepFollowerBus, FramesBeforeATruthPoseAreThatStepsInputStampedWithItsTime) {
  Pair p;
  LockstepFollowerBus bus(p.bus(), protocol::NodeIds{}, 10000);
  std::atomic<bool> stop{false};
  p.put(truth_frame(0, 1.0f));
  ASSERT_TRUE(bus.wait_step(stop));
  EXPECT_EQ(bus.now_us(), 0u);
  EXPECT_EQ(bus.steps(), 1u);
  hal::CanRxFrame rx;
  EXPECT_FALSE(bus.receive(rx));  // the truth pose itself is not handed to the task

  p.put(reference_frame(0));
  p.put(reference_frame(1));
  p.put(truth_frame(1, 1.5f));
  ASSERT_TRUE(bus.wait_step(stop));
  EXPECT_EQ(bus.now_us(), 10000u);
  EXPECT_EQ(bus.truth_counter(), 1);
  EXPECT_FLOAT_EQ(static_cast<float>(bus.truth_pose()(0)), 1.5f);
  for (std::uint8_t c : {0, 1}) {
    ASSERT_TRUE(bus.receive(rx));
    EXPECT_EQ(rx.frame.id, 0x103u);
    EXPECT_EQ(protocol::frame_counter(rx.frame), c);
    EXPECT_EQ(rx.timestamp_us, 10000u);
  }
  EXPECT_FALSE(bus.receive(rx));
}

TEST(LockstepFollowerBus, CorruptTruthPoseIsNoStep) {
  Pair p;
  LockstepFollowerBus bus(p.bus(), protocol::NodeIds{}, 10000);
  std::atomic<bool> stop{false};
  hal::CanFrame bad = truth_frame(0, 1.0f);
  bad.data[3] ^= 0x01;  // CRC no longer matches
  p.put(bad);
  p.put(truth_frame(1, 2.0f));
  ASSERT_TRUE(bus.wait_step(stop));
  EXPECT_EQ(bus.steps(), 1u);
  EXPECT_FLOAT_EQ(static_cast<float>(bus.truth_pose()(0)), 2.0f);
}

TEST(LockstepFollowerBus, DeliversTruthPosesWhenAsked) {
  Pair p;
  LockstepFollowerBus bus(p.bus(), protocol::NodeIds{}, 10000, true);
  std::atomic<bool> stop{false};
  p.put(truth_frame(0, 1.0f));
  ASSERT_TRUE(bus.wait_step(stop));
  hal::CanRxFrame rx;
  ASSERT_TRUE(bus.receive(rx));
  EXPECT_EQ(rx.frame.id, 0x7D2u);
}

TEST(LockstepFollowerBus, WaitStepReturnsFalseOnceStopped) {
  Pair p;
  LockstepFollowerBus bus(p.bus(), protocol::NodeIds{}, 10000);
  std::atomic<bool> stop{true};
  EXPECT_FALSE(bus.wait_step(stop));
}

TEST(LockstepAck, ReaderSeesTheAcknowledgedCounterAndSkipsOlderOnes) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("diffbot-lockstep-" + std::to_string(::getpid()))).string();
  {
    LockstepAckReader reader(path);
    ASSERT_TRUE(reader.error().empty()) << reader.error();
    LockstepAckWriter writer(path);
    ASSERT_TRUE(writer.error().empty()) << writer.error();
    EXPECT_FALSE(reader.wait(3, 1000, false));  // absent and nothing there: no wait
    writer.ack(1);
    writer.ack(2);
    writer.ack(3);
    EXPECT_TRUE(reader.wait(3, 100, false));  // any acknowledgement makes the writer present
    EXPECT_FALSE(reader.wait(4, 20, true));   // silent for 20 ms
  }
  std::filesystem::remove(path);
}

TEST(LockstepAck, WriterMayOpenBeforeTheReader) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("diffbot-lockstep-w-" + std::to_string(::getpid())))
          .string();
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  {
    LockstepAckWriter writer(path);  // no reader yet: a plain O_WRONLY open would fail with ENXIO
    ASSERT_TRUE(writer.error().empty()) << writer.error();
    LockstepAckReader reader(path);
    writer.ack(7);
    EXPECT_TRUE(reader.wait(7, 100, true));
  }
  std::filesystem::remove(path);
}

TEST(LockstepAck, WriterWithoutTheFifoSaysWhy) {
  LockstepAckWriter writer("/nonexistent-dir/fifo");
  EXPECT_NE(writer.error().find("/nonexistent-dir/fifo"), std::string::npos);
}

}  // namespace
}  // namespace diffbot::tools
