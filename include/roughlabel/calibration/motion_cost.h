// The motion factors of the calibration graph between consecutive keyframes (SPEC §8): dead
// reckoning (the planar increment), the body tilt's first-order increment and the gyro's
// integrated rotation. The accelerometer factor is in inertial_cost.h. Parameter blocks:
// parameter_blocks.h.
#pragma once

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "roughlabel/calibration/motion_model.h"
#include "roughlabel/calibration/parameter_blocks.h"
#include "roughlabel/calibration/propagation.h"

namespace roughlabel::calibration {

// Dead-reckoning relative-pose factor between consecutive keyframes a and b (SPEC §4, eq.
// 4.1): the measured increment (dx, dy, dθ) over dt seconds, corrected by the speed scale and
// the yaw-rate bias, against the increment of the two pose variables. The translation error is
// whitened along and across the direction of travel.
struct DeadReckoningIncrement {
  double dx_m = 0, dy_m = 0, dtheta_rad = 0, dt_s = 0;
  double sigma_along_m = 0.01, sigma_across_m = 0.01, sigma_theta_rad = 0.001;
  // false: the heading residual is 0 (the gyro rotation factor constrains the heading).
  bool use_heading = true;
};

class DeadReckoningCost {
 public:
  explicit DeadReckoningCost(const DeadReckoningIncrement& m) : m_(m) {
    heading_ = std::hypot(m.dx_m, m.dy_m) > 1e-9 ? std::atan2(m.dy_m, m.dx_m) : 0.0;
  }

  template <typename T>
  bool operator()(const T* pa, const T* pb, const T* motion, T* residual) const {
    T dx, dy, dth;
    RelativePose(pa[kPoseX], pa[kPoseY], pa[kPoseTheta], pb[kPoseX], pb[kPoseY], pb[kPoseTheta],
                 &dx, &dy, &dth);
    // The measured increment corrected by the speed scale and the yaw-rate bias (the motion
    // model, CorrectIncrement).
    const PlanarIncrement<T> m = CorrectIncrement(m_.dx_m, m_.dy_m, m_.dtheta_rad, m_.dt_s, motion);
    const double ch = std::cos(heading_), sh = std::sin(heading_);
    const T ex = dx - m.dx_m, ey = dy - m.dy_m;
    residual[0] = (ch * ex + sh * ey) / m_.sigma_along_m;
    residual[1] = (-sh * ex + ch * ey) / m_.sigma_across_m;
    residual[2] = m_.use_heading ? (dth - m.dtheta_rad) / m_.sigma_theta_rad : T(0.0);
    return true;
  }

  static ceres::CostFunction* Create(const DeadReckoningIncrement& m) {
    return new ceres::AutoDiffCostFunction<DeadReckoningCost, 3, kPoseSize, kPoseSize, kMotionSize>(
        new DeadReckoningCost(m));
  }

 private:
  DeadReckoningIncrement m_;
  double heading_ = 0.0;
};

// Body-tilt factor between consecutive keyframes a and b: the roll and pitch change against
// the integrated gyro roll and pitch rates (less their biases) with the first-order Euler
// coupling to the yaw turned in between (see FrameTiming), and the height change against the
// climb along the mean pitch over the forward distance dx. 3 residuals.
struct TiltIncrement {
  Eigen::Vector3d gyro_integral_rad = Eigen::Vector3d::Zero();  // ∫ω dt over [t_a, t_b]
  double dx_m = 0.0;                                            // forward distance, frame a
  double dt_s = 0.0;
  double sigma_tilt_rad = 0.001;
  double sigma_height_m = 0.02;
  // false: the roll and pitch residuals are 0 (the gyro rotation factor constrains them).
  bool use_tilt = true;
  // false: the height residual is 0 (the accelerometer factor constrains the height, and a
  // body pitching on its suspension does not climb).
  bool use_height = true;
};

class TiltIncrementCost {
 public:
  explicit TiltIncrementCost(const TiltIncrement& m) : m_(m) {}

  template <typename T>
  bool operator()(const T* ta, const T* tb, const T* bias, T* residual) const {
    const T roll_mean = 0.5 * (ta[1] + tb[1]), pitch_mean = 0.5 * (ta[2] + tb[2]);
    const T droll =
        m_.gyro_integral_rad.x() - bias[0] * m_.dt_s + pitch_mean * m_.gyro_integral_rad.z();
    const T dpitch =
        m_.gyro_integral_rad.y() - bias[1] * m_.dt_s - roll_mean * m_.gyro_integral_rad.z();
    residual[0] = m_.use_tilt ? (tb[1] - ta[1] - droll) / m_.sigma_tilt_rad : T(0.0);
    residual[1] = m_.use_tilt ? (tb[2] - ta[2] - dpitch) / m_.sigma_tilt_rad : T(0.0);
    residual[2] =
        m_.use_height ? (tb[0] - ta[0] + pitch_mean * m_.dx_m) / m_.sigma_height_m : T(0.0);
    return true;
  }

  static ceres::CostFunction* Create(const TiltIncrement& m) {
    return new ceres::AutoDiffCostFunction<TiltIncrementCost, 3, kTiltSize, kTiltSize,
                                           kTiltBiasSize>(new TiltIncrementCost(m));
  }

 private:
  TiltIncrement m_;
};

// Gyro rotation factor between consecutive keyframes a and b: the attitude change R_aᵀ R_b
// against the gyro's integrated rotation ΔR (DeadReckoningTable::GyroRotation) with the rate
// biases b = (roll, pitch, yaw) removed, r = Log((E ΔR E)ᵀ R_aᵀ R_b) / σ with E = Exp(-b dt/2)
// (the rotation part of IMU preintegration: Forster et al., "On-Manifold Preintegration for
// Real-Time Visual-Inertial Odometry", IEEE T-RO 2017, eq. 26). The symmetric split stands in
// for the bias Jacobian: by the symmetric BCH formula E Exp(θ) E = Exp(θ - b dt) up to
// |b| dt |θ|² / 6 (2e-5 rad at 0.01 rad/s, 0.5 s and a 0.15 rad turn), where a one-sided
// ΔR Exp(-b dt) errs by |b| dt |θ| / 2 (4e-4 rad). Exact ZYX kinematics, so the heading change
// of a tilted body turning and the roll/pitch coupling need no small-angle model. 3 residuals.
struct GyroRotationIncrement {
  Eigen::Quaterniond a_from_b = Eigen::Quaterniond::Identity();  // measured ΔR = R_a_from_b
  double dt_s = 0.0;
  double sigma_rad = 1e-4;
};

class GyroRotationCost {
 public:
  explicit GyroRotationCost(const GyroRotationIncrement& m)
      : m_(m), delta_(m.a_from_b.toRotationMatrix()) {}

  // pose (x, y, θ), tilt (z, roll, pitch); tilt_bias (roll, pitch rate), motion (scale, yaw
  // rate bias).
  template <typename T>
  bool operator()(const T* pa, const T* pb, const T* ta, const T* tb, const T* tilt_bias,
                  const T* motion, T* residual) const {
    const Eigen::Matrix<T, 3, 3> rel = BodyAttitude(pa, ta).transpose() * BodyAttitude(pb, tb);
    const double h = 0.5 * m_.dt_s;
    const T neg_half_bias_dt[3] = {-tilt_bias[kRollRateBias] * h, -tilt_bias[kPitchRateBias] * h,
                                   -motion[kYawRateBias] * h};
    Eigen::Matrix<T, 3, 3> e;
    ceres::AngleAxisToRotationMatrix(neg_half_bias_dt, ceres::ColumnMajorAdapter3x3(e.data()));
    const Eigen::Matrix<T, 3, 3> measured = e * delta_.cast<T>() * e;
    const Eigen::Matrix<T, 3, 3> error = measured.transpose() * rel;
    T aa[3];
    ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(error.data()), aa);
    for (int i = 0; i < 3; ++i) residual[i] = aa[i] / m_.sigma_rad;
    return true;
  }

  static ceres::CostFunction* Create(const GyroRotationIncrement& m) {
    return new ceres::AutoDiffCostFunction<GyroRotationCost, 3, kPoseSize, kPoseSize, kTiltSize,
                                           kTiltSize, kTiltBiasSize, kMotionSize>(
        new GyroRotationCost(m));
  }

 private:
  GyroRotationIncrement m_;
  Eigen::Matrix3d delta_;
};

}  // namespace roughlabel::calibration
