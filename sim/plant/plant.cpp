#include "plant/plant.hpp"

#include <algorithm>
#include <stdexcept>

namespace diffbot::sim {

Plant::Plant(const PlantConfig& config) : config_(config) {
  if (config.substeps < 1) throw std::invalid_argument("plant.substeps must be >= 1");
  if (!(config.u_max > 0.0)) throw std::invalid_argument("plant.u_max must be > 0");
  if (!(config.payload > -config.robot.mc)) throw std::invalid_argument("plant.payload must be > -plant.mc");
  if (!model_.set_imperfections(config.imperfections))
    throw std::invalid_argument("plant: Coulomb friction must be >= 0, its speed and the motor scales > 0");
  if (!model_.configure(with_payload(config.robot, config.payload)))
    throw std::invalid_argument("plant: mc, La, r, R must be > 0, Ra >= 0 and M positive definite");
}

void Plant::step(const Vec2& u, const Vec2& tau_d, double T) {
  Vec2 us;
  for (int j = 0; j < 2; ++j) us(j) = std::clamp(u(j), -config_.u_max, config_.u_max);
  if (!us.allFinite()) us.setZero();  // a broken command never reaches the motors
  u_applied_ = us;
  model_.step(x_, us, tau_d, T, config_.substeps, config_.integrator);
}

core::BlockState<double> Plant::block_state() const {
  core::BlockState<double> b;
  b.pose = x_.segment<3>(0);
  b.wheel = x_.segment<2>(3);
  b.current = x_.segment<2>(5);
  return b;
}

}  // namespace diffbot::sim
