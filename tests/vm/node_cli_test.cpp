// bench_nodes node_cli.hpp and truth_pose.hpp: the shared options, names and the SimTruthPose stream.

#include "diffbot/bench/node_cli.hpp"

#include <deque>
#include <vector>

#include <gtest/gtest.h>

#include "lockstep/truth_pose.hpp"

namespace diffbot::tools {
namespace {

struct LoopBus {  // every frame sent is received back, stamped `now`
  std::deque<hal::CanRxFrame> q;
  std::uint64_t now = 0;
  hal::CanTxResult send(const hal::CanFrame& f) {
    q.push_back({f, now});
    return hal::CanTxResult::kQueued;
  }
  bool receive(hal::CanRxFrame& out) {
    if (q.empty()) return false;
    out = q.front();
    q.pop_front();
    return true;
  }
  bool set_filters(const hal::CanFilter*, std::size_t) { return true; }
  [[nodiscard]] hal::CanBusState state() const { return hal::CanBusState::kErrorActive; }
  [[nodiscard]] hal::CanCounters counters() const { return {}; }
  void recover() {}
};

int parse(CLI::App& app, std::vector<std::string> args) {
  std::vector<const char*> argv{"prog"};
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return e.get_exit_code();
  }
  return 0;
}

TEST(BusOptions, NodeIdSetsTheOwnRoleAndTheOthersHaveTheirOptions) {
  CLI::App app;
  BusOptions o;
  add_bus_options(app, o, protocol::NodeRole::kDriver);
  ASSERT_EQ(parse(app, {"--can", "vcan0", "--node-id", "5", "--controller-id", "4", "--vision-id", "9"}), 0);
  EXPECT_EQ(o.iface, "vcan0");
  EXPECT_EQ(o.ids.driver, 5);
  EXPECT_EQ(o.ids.controller, 4);
  EXPECT_EQ(o.ids.vision, 9);
}

TEST(BusOptions, CanIsRequiredAndIdsAreChecked) {
  {
    CLI::App app;
    BusOptions o;
    add_bus_options(app, o, protocol::NodeRole::kController);
    EXPECT_NE(parse(app, {"--node-id", "1"}), 0);
  }
  {
    CLI::App app;
    BusOptions o;
    add_bus_options(app, o, protocol::NodeRole::kController);
    EXPECT_NE(parse(app, {"--can", "vcan0", "--node-id", "16"}), 0);
  }
  {
    CLI::App app;
    BusOptions o;
    add_bus_options(app, o, protocol::NodeRole::kController);
    EXPECT_NE(parse(app, {"--can", "vcan0", "--controller-id", "2"}), 0);  // that is --node-id here
  }
}

TEST(NodeNames, FaultBitsAndStates) {
  EXPECT_EQ(fault_names(0), "none");
  EXPECT_EQ(fault_names(protocol::kFaultReferenceTimeout), "reference-timeout");
  EXPECT_EQ(fault_names(protocol::kFaultReferenceTimeout | protocol::kFaultSequence),
            "reference-timeout|sequence");
  EXPECT_EQ(fault_names(protocol::kFaultConfig), "config");
  EXPECT_STREQ(state_name(protocol::NodeState::kRunning), "running");
  EXPECT_STREQ(state_name(protocol::NodeState::kEstop), "estop");
}

TEST(TruthPose, SentPoseIsReceivedWrappedAndWithinTheProtocolResolution) {
  LoopBus bus;
  TruthPoseSender sender(protocol::NodeIds{});
  TruthPoseReceiver receiver(protocol::NodeIds{});
  EXPECT_EQ(sender.next_counter(), 0);
  ASSERT_TRUE(sender.send(bus, Eigen::Vector3d(3.7996, -0.7936, 2 * M_PI - 0.1)));
  EXPECT_EQ(sender.next_counter(), 1);
  hal::CanRxFrame rx;
  ASSERT_TRUE(bus.receive(rx));
  EXPECT_EQ(rx.frame.id, 0x7D2u);
  ASSERT_TRUE(receiver.on_frame(rx));
  const auto pose = receiver.fresh(0, 1000);
  ASSERT_TRUE(pose.has_value());
  EXPECT_NEAR((*pose)(0), 3.7996, 0.0005);
  EXPECT_NEAR((*pose)(1), -0.7936, 0.0005);
  EXPECT_NEAR((*pose)(2), -0.1, 0.00005);
  EXPECT_FALSE(receiver.fresh(5000, 1000).has_value());  // too old
}

TEST(TruthPose, RefusedOutsideTheSignalRangeAndCorruptFramesAreRejected) {
  LoopBus bus;
  TruthPoseSender sender(protocol::NodeIds{});
  EXPECT_FALSE(sender.send(bus, Eigen::Vector3d(40.0, 0.0, 0.0)));
  EXPECT_TRUE(bus.q.empty());
  ASSERT_TRUE(sender.send(bus, Eigen::Vector3d(1.0, 0.0, 0.0)));
  hal::CanRxFrame rx;
  ASSERT_TRUE(bus.receive(rx));
  rx.frame.data[2] ^= 0x10;
  TruthPoseReceiver receiver(protocol::NodeIds{});
  EXPECT_FALSE(receiver.on_frame(rx));
  EXPECT_EQ(receiver.rejected(), 1u);
  EXPECT_FALSE(receiver.fresh(0, 1000).has_value());
  hal::CanRxFrame other{};
  other.frame.id = 0x103;
  EXPECT_FALSE(receiver.on_frame(other));
  EXPECT_EQ(receiver.rejected(), 1u);  // not a SimTruthPose: ignored, not counted
}

}  // namespace
}  // namespace diffbot::tools
