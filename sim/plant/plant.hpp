#pragma once
/// The simulator's plant: model (1) in double precision with the supply limit on the input voltage and a
/// disturbance torque input tau_d, integrated by RK4 with substeps (default) or explicit Euler.

#include "plant/plant_model.hpp"

namespace diffbot::sim {

using State7 = PlantState<double>;
using Vec2 = Eigen::Vector2d;

struct PlantConfig {
  core::RobotParams<double> robot{};  ///< the TRUE parameters (may differ from the controller's nominal ones)
  double payload = 0.0;               ///< extra mass on the body [kg]; scales the body inertia with it
  double u_max = 24.0;                ///< supply voltage [V]
  Integrator integrator = Integrator::kRk4;
  int substeps = 10;  ///< integration steps per control period, at least (more where the plant needs them)
  PlantImperfections<double> imperfections{};  ///< Coulomb friction, motor mismatch (the robot zoo)
};

class Plant {
 public:
  /// Throws std::invalid_argument naming the bad setting.
  explicit Plant(const PlantConfig& config);

  [[nodiscard]] State7 derivative(const State7& x, const Vec2& u, const Vec2& tau_d) const {
    return model_.derivative(x, u, tau_d);
  }

  /// Advances the state by T with u held (zero-order hold); u is saturated to +-u_max first and a non-finite
  /// command is replaced by 0 V.
  void step(const Vec2& u, const Vec2& tau_d, double T);

  void set_state(const State7& x) { x_ = x; }
  [[nodiscard]] const State7& state() const { return x_; }
  [[nodiscard]] core::BlockState<double> block_state() const;
  [[nodiscard]] const PlantConfig& config() const { return config_; }
  [[nodiscard]] const core::RobotParams<double>& params() const { return model_.params(); }
  /// The integration steps one step(T) takes: plant.substeps, or more where the fastest mode needs them.
  [[nodiscard]] int steps_per_period(double T) const { return model_.steps_for(T, config_.substeps); }
  /// |lambda| [1/s] of the plant's fastest mode (wheel speeds and currents).
  [[nodiscard]] double fastest_rate() const { return model_.fastest_rate(); }
  /// The input applied by the last step() after saturation.
  [[nodiscard]] const Vec2& applied_input() const { return u_applied_; }

 private:
  PlantConfig config_;
  PlantModel<double> model_;
  State7 x_ = State7::Zero();
  Vec2 u_applied_ = Vec2::Zero();
};

}  // namespace diffbot::sim
