// IMU preintegration between two keyframe times (Forster et al., "On-Manifold Preintegration
// for Real-Time Visual-Inertial Odometry", IEEE T-RO 2017, eqs. 33 and 44): the rotation,
// velocity and position increments of the IMU expressed in the body frame at t0, integrated
// from the gyro and the accelerometer over the trapezoid intervals of a DeadReckoningTable,
// with their first-order Jacobians with respect to the gyro and accelerometer biases. With
// R_a, v_a, p_a the body attitude, IMU velocity and IMU position at t0 (world z up, gravity
// g = (0, 0, -g0)):
//   v_b = v_a + g dt + R_a Δv,   p_b = p_a + v_a dt + ½ g dt² + R_a Δp.
#pragma once

#include <Eigen/Core>

#include "roughlabel/calibration/propagation.h"

namespace roughlabel::calibration {

struct ImuPreintegration {
  double dt_s = 0.0;
  Eigen::Matrix3d delta_r = Eigen::Matrix3d::Identity();  // R_t0_from_t1
  Eigen::Vector3d delta_v = Eigen::Vector3d::Zero();      // m/s
  Eigen::Vector3d delta_p = Eigen::Vector3d::Zero();      // m
  // d(Δv)/d(b) and d(Δp)/d(b) at the integration's biases, b_a the accelerometer's (m/s²,
  // robot axes, measured = true + b_a) and b_g the gyro's (rad/s, robot axes: roll, pitch,
  // yaw rate). Δv(b + δb) ≈ Δv + dv_dba δb_a + dv_dbg δb_g (and the same for Δp).
  Eigen::Matrix3d dv_dba = Eigen::Matrix3d::Zero(), dp_dba = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dv_dbg = Eigen::Matrix3d::Zero(), dp_dbg = Eigen::Matrix3d::Zero();
};

// Integrates over [t0, t1] (t1 >= t0, partial intervals at either end): each interval is
// driven by the mean of its two samples (as DeadReckoningTable's), its rotation taken at the
// interval's midpoint. The accelerometer Jacobians are exact (the increments are linear in
// b_a); the gyro Jacobians are central differences (step 1e-4 rad/s).
ImuPreintegration PreintegrateImu(const DeadReckoningTable& table, double t0_s, double t1_s,
                                  const Eigen::Vector3d& gyro_bias_radps = Eigen::Vector3d::Zero(),
                                  const Eigen::Vector3d& accel_bias_mps2 = Eigen::Vector3d::Zero());

}  // namespace roughlabel::calibration
