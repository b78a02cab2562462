// The control task's tick never touches the heap: over the virtual bus with every stream flowing, and in the
// in-process closed loop with the software plant as its drives (the emulated MCU's rig).

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "alloc_counter.hpp"
#include "diffbot/app/control_task.hpp"
#include "diffbot/app/native_drives.hpp"
#include "diffbot/hal/virtual_can.hpp"
#include "paper_rig.hpp"
#include "runner/run.hpp"

namespace diffbot::app {
namespace {

TEST(ControlTaskAllocation, TenThousandTicksAllocateNothing) {
  hal::ManualClock clock;
  hal::VirtualCanBus bus(clock, hal::VirtualCanFaults{}, 1);
  auto& fw = bus.attach("controller");
  auto& peer = bus.attach("peer");
  NativeDrives<hal::VirtualCanPort> drives(fw);
  ControlTask<hal::VirtualCanPort, NativeDrives<hal::VirtualCanPort>> task;
  const protocol::NodeIds ids{};
  ASSERT_TRUE(drives.configure(ids, TaskConfig<>{}.e2e));
  // The scripted wheels do not follow the reference: over 100 s the pose leaves it, which the divergence
  // monitor would rightly stop. This test is about the heap, so it tracks on.
  TaskConfig<> config;
  config.divergence.enabled = false;
  ASSERT_TRUE(task.configure(config));
  protocol::AliveCounter fb[2], ref, cmd;
  std::uint16_t enc = 0;
  auto period = [&](int k) {
    for (int j = 0; j < 2; ++j) {
      protocol::MotorFeedback m;
      m.wheel = j ? protocol::Wheel::kLeft : protocol::Wheel::kRight;
      m.wheel_speed = 1.0f;
      m.encoder_count = enc;
      hal::CanFrame f;
      (void)protocol::encode(m, fb[j].next(), ids, f);
      (void)peer.send(f);
    }
    enc = static_cast<std::uint16_t>(enc + 300);
    hal::CanFrame f;
    if (k % 3 == 0 &&
        protocol::encode(protocol::Reference{0.2f, 0.1f}, ref.next(), ids, f) == protocol::EncodeStatus::kOk)
      (void)peer.send(f);
    if (k == 2 && protocol::encode(protocol::Command{protocol::CommandCode::kEnable}, cmd.next(), ids, f) ==
                      protocol::EncodeStatus::kOk)
      (void)peer.send(f);
    clock.advance(500);
    task.tick(fw, drives, clock.now_us());
    hal::CanRxFrame rx;
    while (peer.receive(rx)) {
    }
    clock.advance(9500);
  };
  for (int k = 0; k < 10; ++k) period(k);
  ASSERT_EQ(task.status().supervisor.state, State::kRunning);
  test::start_counting_allocations();
  for (int k = 10; k < 10010; ++k) period(k);
  EXPECT_EQ(test::stop_counting_allocations(), 0);
  EXPECT_EQ(task.status().supervisor.state, State::kRunning);
}

TEST(ControlTaskAllocation, TheInProcessClosedLoopAllocatesNothing) {
  auto rig = std::make_unique<sim::emulated::PaperRig>();
  ASSERT_TRUE(rig->configure());
  rig->schedule.ticks = 10000;
  unsigned ticks = 0;
  bool running = false;
  test::start_counting_allocations();
  sim::run_robot(rig->world, rig->task, rig->references, rig->bench, rig->schedule,
                 sim::emulated::NoDisturbance{}, [&](const sim::TickRecord&, const sim::emulated::Task& t) {
                   ++ticks;
                   running = t.status().supervisor.state == State::kRunning;
                 });
  EXPECT_EQ(test::stop_counting_allocations(), 0);
  EXPECT_EQ(ticks, 10000u);
  EXPECT_TRUE(running);
}

TEST(SimulatorMemory, ARunAllocatesTheSameWhateverItsDuration) {
  // Ticks stream to the sink and the summary accumulates on line: a run ten times as long allocates the same
  // number of blocks, in process and over the virtual bus.
  for (const bool virtual_bus : {false, true}) {
    sim::Scenario s;
    s.references = sim::ReferenceMode::kTruth;
    auto allocations = [&](double duration) {
      s.duration = duration;
      test::start_counting_allocations();
      const sim::RunResult r = virtual_bus ? sim::run_virtual_bus(s) : sim::run_closed_loop(s);
      const long n = test::stop_counting_allocations();
      EXPECT_EQ(r.outcome, sim::RunOutcome::kCompleted);
      EXPECT_EQ(r.summary.ticks, static_cast<unsigned>(std::lround(duration / s.T)));
      return n;
    };
    const long short_run = allocations(10.0);
    EXPECT_GT(short_run, 0);
    EXPECT_EQ(allocations(100.0), short_run) << (virtual_bus ? "virtual bus" : "in process");
  }
}

}  // namespace
}  // namespace diffbot::app
