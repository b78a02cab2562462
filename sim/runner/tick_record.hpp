#pragma once
/// What the simulator records on every control tick of a run. Header-only (the emulated MCU uses it too).

#include <array>

#include <Eigen/Core>

#include "plant/plant_model.hpp"

namespace diffbot::sim {

struct TickRecord {
  double t = 0.0;                                           ///< the period's start: when the drives sampled
  PlantState<double> plant = PlantState<double>::Zero();    ///< true state chi_k at the sample
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();      ///< chi_1delta,k (world frame)
  Eigen::Vector3d measured_pose = Eigen::Vector3d::Zero();  ///< the task's odometry (world frame)
  double v_ref = 0.0, omega_ref = 0.0;                      ///< limited reference twist
  double v_cmd = 0.0, omega_cmd = 0.0;  ///< twist the task was asked for (vision or truth), before the limits
  bool vision_frame = false;            ///< a camera frame was processed since the last tick
  bool vision_estimate = false;         ///< ... and gave a pose estimate
  Eigen::Vector2d wheel_desired = Eigen::Vector2d::Zero();    ///< chi_2delta,k
  Eigen::Vector2d current_desired = Eigen::Vector2d::Zero();  ///< chi_3delta,k
  Eigen::Vector2d u = Eigen::Vector2d::Zero();                ///< voltage sent to the drives
  bool saturated = false;
  bool valid = true;             ///< the controller accepted its input
  bool running = false;          ///< the task was tracking or braking this tick
  double feedback_age_us = 0.0;  ///< how old the older wheel sample was when the task computed
  bool late = false;             ///< synchronous: computed at the deadline without both samples of the cycle
  bool measured = false;         ///< both wheels' new samples were in (else the controller predicted)
  std::array<double, 7> identification_error{};
  double clf_margin = 0.0;
  bool clf_valid = false;
  Eigen::Vector2d tau_d = Eigen::Vector2d::Zero();
};

}  // namespace diffbot::sim
