#pragma once
/// A robot of a scenario: the firmware's control task with controller C, the reference node (vision or
/// truth-fed), the bench node and the loop's schedule, around a world (InProcessWorld, or the virtual bus
/// in runner/run.cpp). What every host run and the tests that look inside the controller use; the loop
/// itself is run_robot() (runner/robot_loop.hpp). Host code.

#include <cstdint>
#include <memory>
#include <random>
#include <stdexcept>

#include "diffbot/app/control_task.hpp"
#include "nodes/bench_node.hpp"
#include "nodes/reference_source.hpp"
#include "nodes/vision_reference_node.hpp"
#include "runner/node_configs.hpp"
#include "runner/robot_loop.hpp"
#include "runner/run.hpp"
#include "scenario/scenario.hpp"

namespace diffbot::sim {

/// The scenario's reference node on port type P: the vision pipeline on rendered images, or the planner
/// fed by the true pose.
template <class P>
class ScenarioReferences {
 public:
  explicit ScenarioReferences(const Scenario& s) : truth_(reference_source_config(s), s.goal) {
    if (s.references == ReferenceMode::kVision) vision_ = std::make_unique<VisionReferenceNode<P>>(s, ids_);
  }
  void observe(const hal::CanRxFrame& rx) {
    if (vision_) vision_->observe(rx);
  }
  ReferencePoll poll(P& bus, std::uint64_t now_us, const core::Vec3<double>& true_pose) {
    return vision_ ? vision_->poll(bus, now_us, true_pose) : truth_.poll(bus, now_us, true_pose);
  }
  [[nodiscard]] std::uint32_t sent() const { return vision_ ? vision_->sent() : truth_.source().sent(); }
  [[nodiscard]] const VisionReferenceNode<P>* vision() const { return vision_.get(); }

 private:
  protocol::NodeIds ids_{};
  TruthReferences<P> truth_;
  std::unique_ptr<VisionReferenceNode<P>> vision_;
};

/// The in-process world of a scenario: its true plant as the task's drives, at the start pose, with the
/// scenario's sensor noise. Throws std::invalid_argument naming a bad plant setting, ScenarioError for VESC
/// drives (drive.protocol = vesc runs over the virtual bus only).
[[nodiscard]] inline std::unique_ptr<InProcessWorld<GaussianNoise>> in_process_world(const Scenario& s) {
  if (s.drive.protocol != app::DriveProtocol::kNative)
    throw ScenarioError(
        "drive.protocol = vesc needs the virtual bus (diffbot-sim --bus virtual): the in-process world has "
        "no CAN drives");
  const PlantDriveConfig drive = plant_drive_config(s);
  PlantState<double> x0 = PlantState<double>::Zero();
  x0.segment<3>(0) = s.start;
  auto world = std::make_unique<InProcessWorld<GaussianNoise>>(GaussianNoise(s.seed));
  if (!world->configure(drive, x0, s.drive.sync, microseconds(s.T)))
    throw std::invalid_argument("the plant refused its settings (plant.*)");
  return world;
}

template <class C, class World>
class Robot {
 public:
  using S = typename C::Scalar;
  using Port = typename World::Port;
  using Task = app::ControlTask<typename World::TaskPort, typename World::Motors, C>;

  /// Throws ScenarioError or std::invalid_argument on settings a node refuses.
  Robot(const Scenario& s, World& world, const typename C::Settings& settings)
      : scenario_(s),
        world_(world),
        schedule_(loop_schedule(s, World::kVirtualBus)),
        bench_(bench_schedule(s), protocol::NodeIds{}),
        references_(s),
        torque_rng_(s.seed ^ 0x9e3779b97f4a7c15ULL) {
    if (!task_.configure(task_config<S>(s, World::kVirtualBus), settings))
      throw std::invalid_argument("the control task refused its configuration (controller.* keys)");
  }

  /// Runs the scenario's duration; sink(record, task) after every tick.
  template <class Sink>
  void run(Sink&& sink) {
    const auto disturbance = [this](std::uint64_t t_us) {
      return disturbance_at(scenario_.disturbance, static_cast<double>(t_us) * 1e-6, torque_rng_);
    };
    run_robot(world_, task_, references_, bench_, schedule_, disturbance, sink);
  }

  [[nodiscard]] const Task& task() const { return task_; }
  [[nodiscard]] const LoopSchedule& schedule() const { return schedule_; }
  [[nodiscard]] const ScenarioReferences<Port>& references() const { return references_; }
  [[nodiscard]] const BenchNode<Port>& bench() const { return bench_; }

 private:
  const Scenario& scenario_;
  World& world_;
  LoopSchedule schedule_;
  Task task_{};
  BenchNode<Port> bench_;
  ScenarioReferences<Port> references_;
  std::mt19937_64 torque_rng_;
};

}  // namespace diffbot::sim
