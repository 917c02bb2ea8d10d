// Dead reckoning (thesis eq. 4.1, SPEC §4) written for the calibration's own use: a table of
// planar poses at the IMU stamps, and a pose at any (possibly Ceres-Jet) time obtained by
// running eq. 4.1 over the part of the sample interval that contains it. Because the time may
// be a Jet, d(pose)/d(time) = (v cos θ, v sin θ, ω) flows into the Jacobians, which is what
// gives the camera-IMU time offset a derivative (SPEC §8).
#pragma once

#include <ceres/jet.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "roughlabel/core/sensor_data.h"

namespace roughlabel::calibration {

// Speed and body rates on the IMU clock: v interpolated to the IMU stamps, ω the angular rate
// in the robot frame (R_robot_from_imu * gyro, SPEC §4): z is the yaw rate of eq. 4.1, x and
// y the roll and pitch rates the body-tilt model of the calibration integrates.
struct MotionSample {
  double t_s = 0.0;
  double speed_mps = 0.0;
  double yaw_rate_radps = 0.0;
  double roll_rate_radps = 0.0;
  double pitch_rate_radps = 0.0;
  // Specific force at the IMU in robot axes (R_robot_from_imu * accel, gravity included):
  // the accelerometer factor's preintegration (calibration/preintegration.h) reads it.
  Eigen::Vector3d specific_force_mps2 = Eigen::Vector3d::Zero();
};

// The value of a double or a Ceres Jet (its scalar part).
inline double ScalarValue(double x) { return x; }
template <typename J, int N>
double ScalarValue(const ceres::Jet<J, N>& x) {
  return x.a;
}

// Eq. 4.1 from (0, 0, 0) at the first sample. The interval [t_i, t_{i+1}] is driven by the
// mean of samples i and i+1 (trapezoid) rather than by sample i alone as in the labeler's
// eq. 4.1: a sample is the rate at its stamp, and holding it over the following interval
// delays the path by half a sample period (2.5 ms at 200 Hz), which the calibration would
// otherwise report as part of the camera-IMU time offset.
class DeadReckoningTable {
 public:
  DeadReckoningTable() = default;
  explicit DeadReckoningTable(const std::vector<MotionSample>& motion);

  bool empty() const { return poses_.size() < 2; }
  const std::vector<MotionSample>& motion() const { return motion_; }
  const Path& poses() const { return poses_; }
  double start_s() const { return poses_.front().t_s; }
  double end_s() const { return poses_.back().t_s; }

  // Index i of the interval [t_i, t_{i+1}) containing t, clamped to the table (times outside
  // it extrapolate with the first/last sample's speed and yaw rate).
  int IntervalIndex(double t_s) const;

  // Pose at time t (eq. 4.1 over a partial step: θ_i + ωdt/2 for the heading of the chord).
  template <typename T>
  void PoseAt(const T& t_s, T* x_m, T* y_m, T* theta_rad) const {
    const int i = IntervalIndex(ScalarValue(t_s));
    const PathSample& p = poses_[i];
    const MotionSample& m = interval_[i];
    const T dt = t_s - p.t_s;
    const T theta_mid = p.theta_rad + 0.5 * m.yaw_rate_radps * dt;
    *x_m = p.x_m + m.speed_mps * cos(theta_mid) * dt;
    *y_m = p.y_m + m.speed_mps * sin(theta_mid) * dt;
    *theta_rad = p.theta_rad + m.yaw_rate_radps * dt;
  }
  PathSample PoseAt(double t_s) const {
    PathSample s;
    s.t_s = t_s;
    PoseAt(t_s, &s.x_m, &s.y_m, &s.theta_rad);
    return s;
  }
  // The speed and rates that drive the interval containing t (mean of its two samples).
  const MotionSample& MotionAt(double t_s) const { return interval_[IntervalIndex(t_s)]; }
  // Interval i = [t_i, t_{i+1}] (0 <= i < number of samples - 1) and its driving means.
  const MotionSample& Interval(int i) const { return interval_[i]; }
  double IntervalStart(int i) const { return poses_[i].t_s; }
  double IntervalEnd(int i) const { return poses_[i + 1].t_s; }

  // ∫ω dt (robot-frame roll, pitch, yaw rate) from the first sample to time t, piecewise
  // linear like PoseAt, so a Jet time carries d/dt = ω into the Jacobians.
  template <typename T>
  Eigen::Matrix<T, 3, 1> GyroIntegralAt(const T& t_s) const {
    const int i = IntervalIndex(ScalarValue(t_s));
    const MotionSample& m = interval_[i];
    const T dt = t_s - poses_[i].t_s;
    return Eigen::Matrix<T, 3, 1>(gyro_integral_[i].x() + m.roll_rate_radps * dt,
                                  gyro_integral_[i].y() + m.pitch_rate_radps * dt,
                                  gyro_integral_[i].z() + m.yaw_rate_radps * dt);
  }
  Eigen::Vector3d GyroIntegral(double t0_s, double t1_s) const {
    return GyroIntegralAt(t1_s) - GyroIntegralAt(t0_s);
  }
  // The body's rotation over [t0, t1] integrated from the gyro (robot axes), R_t0_from_t1 =
  // Π Exp(ω_i dt_i) over the trapezoid intervals (partial at either end): the rotation the
  // attitude R = world_from_body undergoes, R(t1) = R(t0) · result. t1 >= t0.
  Eigen::Quaterniond GyroRotation(double t0_s, double t1_s) const;

 private:
  std::vector<MotionSample> motion_;
  std::vector<MotionSample> interval_;  // interval i: mean of samples i and i+1
  Path poses_;
  std::vector<Eigen::Vector3d> gyro_integral_;  // at each sample's stamp
};

// Relative planar pose of b in a's frame: (dx, dy, dθ), both poses in one frame.
template <typename T>
void RelativePose(const T& xa, const T& ya, const T& tha, const T& xb, const T& yb, const T& thb,
                  T* dx, T* dy, T* dth) {
  const T c = cos(tha), s = sin(tha);
  const T ex = xb - xa, ey = yb - ya;
  *dx = c * ex + s * ey;
  *dy = -s * ex + c * ey;
  *dth = thb - tha;
}

// Pose a composed with the increment (dx, dy, dθ) expressed in a's frame.
template <typename T>
void ComposePose(const T& xa, const T& ya, const T& tha, const T& dx, const T& dy, const T& dth,
                 T* x, T* y, T* th) {
  const T c = cos(tha), s = sin(tha);
  *x = xa + c * dx - s * dy;
  *y = ya + s * dx + c * dy;
  *th = tha + dth;
}

// Gyro bias from the samples where the vehicle stands still (|speed| <= max_speed_mps, and
// so for margin_s before and after): the mean robot-frame rate there, and its standard error.
// nullopt with fewer than min_samples.
struct RestGyroBias {
  Eigen::Vector3d rate_radps = Eigen::Vector3d::Zero();  // (roll, pitch, yaw) rate bias
  Eigen::Vector3d sigma_radps = Eigen::Vector3d::Zero();
  int samples = 0;
};
std::optional<RestGyroBias> EstimateRestGyroBias(const std::vector<MotionSample>& motion,
                                                 double max_speed_mps, int min_samples,
                                                 double margin_s = 0.0);

// Builds motion samples on the IMU stamps: speed linearly interpolated from `speed` (held at
// the ends), body rates R_robot_from_imu * gyro (yaw rate: its z, SPEC §4).
std::vector<MotionSample> MotionFromSensors(const std::vector<ImuSample>& imu,
                                            const std::vector<SpeedSample>& speed,
                                            const Eigen::Matrix3d& robot_from_imu_rotation);

}  // namespace roughlabel::calibration
