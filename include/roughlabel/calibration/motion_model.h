// The within-interval motion model of the calibration (SPEC §8), written once for the visual
// factors (LandmarkInCamera), the dead-reckoning factor, the corrected trajectory and the
// re-anchoring warm start: a planar pose carried from one time to another by the
// dead-reckoned increment (thesis eq. 4.1) with the odometry's speed scale and the gyro's
// yaw-rate bias applied, and the body tilt carried by the integrated roll and pitch rates.
// Templated so Ceres Jets (a Jet time: the time offset) flow through.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "roughlabel/calibration/parameter_blocks.h"
#include "roughlabel/calibration/propagation.h"

namespace roughlabel::calibration {

// A planar increment in the frame of its start: dx forward, dy left (m), dθ (rad).
template <typename T>
struct PlanarIncrement {
  T dx_m, dy_m, dtheta_rad;
};

// The dead-reckoned increment from IMU time t0 to t along the table.
template <typename T>
PlanarIncrement<T> DeadReckonedIncrement(const DeadReckoningTable& dr, double t0_s, const T& t_s) {
  double x0, y0, th0;
  dr.PoseAt(t0_s, &x0, &y0, &th0);
  T x1, y1, th1;
  dr.PoseAt(t_s, &x1, &y1, &th1);
  PlanarIncrement<T> inc;
  RelativePose(T(x0), T(y0), T(th0), x1, y1, th1, &inc.dx_m, &inc.dy_m, &inc.dtheta_rad);
  return inc;
}

// The measured increment (dx, dy, dθ) over dt seconds corrected by the motion block (speed
// scale s, yaw-rate bias b): a bias turns the whole increment by -b dt, to first order the
// chord by half of it, and the scale stretches the chord:
//   dθ' = dθ - b dt,   (dx', dy') = s Rot(-b dt / 2) (dx, dy).
// D, E: double or T (a measured increment, a Jet interval).
template <typename T, typename D, typename E>
PlanarIncrement<T> CorrectIncrement(const D& dx_m, const D& dy_m, const D& dtheta_rad,
                                    const E& dt_s, const T* motion) {
  using std::cos;
  using std::sin;
  const T turn = motion[kYawRateBias] * dt_s;  // b dt
  const T chord = -0.5 * turn;
  const T c = cos(chord), s = sin(chord);
  PlanarIncrement<T> out;
  out.dx_m = motion[kSpeedScale] * (c * dx_m - s * dy_m);
  out.dy_m = motion[kSpeedScale] * (s * dx_m + c * dy_m);
  out.dtheta_rad = dtheta_rad - turn;
  return out;
}

// The planar pose (x, y, θ) at the IMU time `from_s` carried to t: the pose composed with the
// corrected dead-reckoned increment between the two times. `increment`, if not null,
// receives that corrected increment (its dx is the climb model's forward distance).
template <typename T>
void CarryPlanar(const DeadReckoningTable& dr, const T* pose, double from_s, const T& t_s,
                 const T* motion, T* carried, PlanarIncrement<T>* increment = nullptr) {
  const PlanarIncrement<T> m = DeadReckonedIncrement(dr, from_s, t_s);
  const PlanarIncrement<T> inc =
      CorrectIncrement(m.dx_m, m.dy_m, m.dtheta_rad, t_s - from_s, motion);
  ComposePose(pose[kPoseX], pose[kPoseY], pose[kPoseTheta], inc.dx_m, inc.dy_m, inc.dtheta_rad,
              &carried[kPoseX], &carried[kPoseY], &carried[kPoseTheta]);
  if (increment != nullptr) *increment = inc;
}

// CarryPlanar on plain path samples (the corrected trajectory, the warm start).
inline PathSample CarryPose(const DeadReckoningTable& dr, const PathSample& from, double t_s,
                            double speed_scale, double gyro_bias_radps) {
  const double pose[3] = {from.x_m, from.y_m, from.theta_rad};
  const double motion[2] = {speed_scale, gyro_bias_radps};
  double carried[3];
  CarryPlanar(dr, pose, from.t_s, t_s, motion, carried);
  return {t_s, carried[kPoseX], carried[kPoseY], carried[kPoseTheta]};
}

// The tilt block (z, roll, pitch) carried over an interval with the gyro integral w = ∫ω dt
// (robot axes) and the corrected forward distance dx: roll and pitch by the Euler kinematics
// to first order in the tilt (d roll/dt = ω_x + pitch ω_z, d pitch/dt = ω_y - roll ω_z), the
// height by the climb along the pitched heading (z' = z - pitch dx).
template <typename T, typename W>
void CarryTilt(const T* tilt, const Eigen::Matrix<W, 3, 1>& w, const T& dx_m, T* carried) {
  carried[kTiltRoll] = tilt[kTiltRoll] + w.x() + tilt[kTiltPitch] * w.z();
  carried[kTiltPitch] = tilt[kTiltPitch] + w.y() - tilt[kTiltRoll] * w.z();
  carried[kTiltZ] = tilt[kTiltZ] - tilt[kTiltPitch] * dx_m;
}

}  // namespace roughlabel::calibration
