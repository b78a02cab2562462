#pragma once
/// One tick of the paper's closed loop, header-only and allocation-free so the same code runs in the host
/// simulator and on the emulated Cortex-M4F:
///   truth -> planner (truth-fed) -> reference (35) -> IONC on the measured state -> plant (1) for T.
/// The plant is integrated in double; the controller runs in S (float or double).

#include <optional>

#include "diffbot/core/controller.hpp"
#include "diffbot/core/defaults.hpp"
#include "diffbot/core/settings_cast.hpp"
#include "plant/plant_model.hpp"

namespace diffbot::sim {

struct LoopConfig {
  double T = 0.01;
  core::Vec3<double> start = core::Vec3<double>::Zero();
  core::Vec3<double> goal = core::Vec3<double>(3.8, -0.8, 0.0);
  core::RobotParams<double> plant{};  ///< true parameters, payload already folded in
  double u_max = 24.0;
  int substeps = 10;
  Integrator integrator = Integrator::kRk4;
  core::IoncSettings<double> ionc = core::default_ionc_settings<double>();
  core::PlannerSettings<double> planner = core::default_planner_settings<double>();
  core::TwistLimits<double> limits = core::default_twist_limits<double>();
};

/// What one tick produced, in the controller's scalar.
template <typename S>
struct LoopTick {
  core::IoncOutput<S> control{};
  core::Vec3<S> reference = core::Vec3<S>::Zero();  ///< chi_1delta,k
  core::Twist<S> twist{};                           ///< limited reference twist
  core::Twist<S> command{};  ///< the twist asked for (planner or vision), before limits
  core::PlannerPhase phase = core::PlannerPhase::kCruise;
  core::Vec2<double> u_applied = core::Vec2<double>::Zero();
};

/// Points of a tick a probe is told about (the emulated MCU's instruction counter measures the stages).
enum class LoopStage { kStart, kControllerStart, kControllerEnd, kEnd };

/// The default probe: nothing.
struct NoStageProbe {
  void operator()(LoopStage) const {}
};

template <typename S, core::TrackingController Controller = core::Ionc<S>>
class LoopCore {
 public:
  /// IONC with the settings in the loop configuration. Returns false on invalid plant or controller settings.
  [[nodiscard]] bool configure(const LoopConfig& c) requires std::same_as<Controller, core::Ionc<S>> {
    return configure(c, core::cast_settings<S>(c.ionc));
  }

  /// Any controller with its own settings. Returns false on invalid plant or controller settings.
  [[nodiscard]] bool configure(const LoopConfig& c, const typename Controller::Settings& settings) {
    config_ = c;
    if (!plant_.configure(c.plant) || !(c.u_max > 0.0) || c.substeps < 1) return false;
    if (!controller_.configure(settings)) return false;
    planner_settings_ = core::cast_settings<S>(c.planner);
    limits_ = core::cast_settings<S>(c.limits);
    x_.setZero();
    x_.template segment<3>(0) = c.start;
    reference_.reset(c.start.template cast<S>());
    planner_.reset();
    return true;
  }

  [[nodiscard]] core::BlockState<double> truth() const {
    core::BlockState<double> b;
    b.pose = x_.template segment<3>(0);
    b.wheel = x_.template segment<2>(3);
    b.current = x_.template segment<2>(5);
    return b;
  }

  /// One control tick on `measured` (the sensed state), then the plant advances by T under tau_d. The
  /// reference twist is the truth-fed planner's, or `command` when given (references from elsewhere, e.g.
  /// the vision pipeline).
  /// `probe(stage)` is called at the start, around the controller step and at the end.
  template <typename Probe = NoStageProbe>
  LoopTick<S> step(const core::BlockState<double>& measured, const core::Vec2<double>& tau_d,
                   const std::optional<core::Twist<double>>& command = std::nullopt,
                   Probe&& probe = Probe{}) {
    probe(LoopStage::kStart);
    LoopTick<S> out;
    core::Twist<S> wanted;
    if (command) {
      wanted = core::Twist<S>{S(command->v), S(command->omega)};
    } else {
      const auto rel = core::relative_pose<S>(config_.goal.template cast<S>(),
                                              x_.template segment<3>(0).template cast<S>());
      const auto plan = planner_.update(rel, planner_settings_);
      wanted = plan.twist;
      out.phase = plan.phase;
    }
    out.command = wanted;
    const S T = S(config_.T);
    reference_.update(wanted, limits_, T);
    core::IoncInput<S> in;
    in.chi = measured.template cast<S>();
    in.reference = reference_.window();
    in.reference_twist = reference_.twist();
    in.twist_ahead = reference_.twist_ahead();
    in.has_twist_ahead = true;
    probe(LoopStage::kControllerStart);
    out.control = controller_.step(in);
    probe(LoopStage::kControllerEnd);
    out.reference = reference_.window()[0];
    out.twist = reference_.twist();
    core::Vec2<double> u = out.control.u.template cast<double>();
    for (int j = 0; j < 2; ++j) u(j) = core::clamp(u(j), -config_.u_max, config_.u_max);
    if (!u.allFinite()) u.setZero();
    out.u_applied = u;
    plant_.step(x_, u, tau_d, config_.T, config_.substeps, config_.integrator);
    reference_.advance();
    probe(LoopStage::kEnd);
    return out;
  }

  [[nodiscard]] const PlantState<double>& plant_state() const { return x_; }
  [[nodiscard]] const Controller& controller() const { return controller_; }

 private:
  LoopConfig config_{};
  PlantModel<double> plant_{};
  PlantState<double> x_ = PlantState<double>::Zero();
  Controller controller_{};
  core::ReferenceGenerator<S> reference_{};
  core::KinematicPlanner<S> planner_{};
  core::PlannerSettings<S> planner_settings_{};
  core::TwistLimits<S> limits_{};
};

}  // namespace diffbot::sim
