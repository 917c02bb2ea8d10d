// The accelerometer factor of the calibration graph: IMU preintegration (preintegration.h)
// between consecutive keyframes against the keyframes' attitudes, IMU positions and IMU
// velocities. Parameter blocks: parameter_blocks.h (velocity[3], accel_bias[3]).
// The dead-reckoning frame's z is up and gravity is (0, 0, -g0) in it: with this factor the
// accelerometer levels the frame, where without it the level prior on the body tilt does.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>

#include "roughlabel/calibration/parameter_blocks.h"
#include "roughlabel/calibration/preintegration.h"

namespace roughlabel::calibration {

struct InertialIncrement {
  ImuPreintegration preintegration;                              // at zero biases
  Eigen::Vector3d imu_position_robot = Eigen::Vector3d::Zero();  // lever arm (robot frame)
  double gravity_mps2 = 9.81;
  double sigma_velocity_mps = 1e-3;
  double sigma_position_m = 1e-4;
};

// 6 residuals (Forster et al. T-RO 2017, eq. 45, with the first-order bias update of eq. 44):
//   r_v = (R_aᵀ (v_b - v_a - g dt) - Δv(b)) / σ_v
//   r_p = (R_aᵀ (p_b - p_a - v_a dt - ½ g dt²) - Δp(b)) / σ_p
// with R = Rz(θ) Ry(pitch) Rx(roll), p the IMU position (x, y, z) + R r_imu, and the gyro
// bias b_g = (roll-rate bias, pitch-rate bias, yaw-rate bias) shared with GyroRotationCost.
class InertialCost {
 public:
  explicit InertialCost(const InertialIncrement& m) : m_(m) {}

  template <typename T>
  bool operator()(const T* pa, const T* ta, const T* va, const T* pb, const T* tb, const T* vb,
                  const T* accel_bias, const T* tilt_bias, const T* motion, T* residual) const {
    using Vec3 = Eigen::Matrix<T, 3, 1>;
    const ImuPreintegration& q = m_.preintegration;
    const Eigen::Matrix<T, 3, 3> r_a = BodyAttitude(pa, ta);
    const Eigen::Matrix<T, 3, 3> r_b = BodyAttitude(pb, tb);
    const Vec3 lever = m_.imu_position_robot.cast<T>();
    const Vec3 p_a = Vec3(pa[0], pa[1], ta[0]) + r_a * lever;
    const Vec3 p_b = Vec3(pb[0], pb[1], tb[0]) + r_b * lever;
    const Vec3 v_a(va[0], va[1], va[2]), v_b(vb[0], vb[1], vb[2]);
    const Vec3 ba(accel_bias[0], accel_bias[1], accel_bias[2]);
    const Vec3 bg(tilt_bias[kRollRateBias], tilt_bias[kPitchRateBias], motion[kYawRateBias]);
    const Vec3 dv = q.delta_v.cast<T>() + q.dv_dba.cast<T>() * ba + q.dv_dbg.cast<T>() * bg;
    const Vec3 dp = q.delta_p.cast<T>() + q.dp_dba.cast<T>() * ba + q.dp_dbg.cast<T>() * bg;
    const Vec3 g(T(0.0), T(0.0), T(-m_.gravity_mps2));
    const T dt(q.dt_s);
    const Vec3 rv = r_a.transpose() * (v_b - v_a - g * dt) - dv;
    const Vec3 rp = r_a.transpose() * (p_b - p_a - v_a * dt - T(0.5) * g * dt * dt) - dp;
    for (int i = 0; i < 3; ++i) {
      residual[i] = rv[i] / m_.sigma_velocity_mps;
      residual[3 + i] = rp[i] / m_.sigma_position_m;
    }
    return true;
  }

  static ceres::CostFunction* Create(const InertialIncrement& m) {
    return new ceres::AutoDiffCostFunction<InertialCost, 6, kPoseSize, kTiltSize, kVelocitySize,
                                           kPoseSize, kTiltSize, kVelocitySize, kAccelBiasSize,
                                           kTiltBiasSize, kMotionSize>(new InertialCost(m));
  }

 private:
  InertialIncrement m_;
};

}  // namespace roughlabel::calibration
