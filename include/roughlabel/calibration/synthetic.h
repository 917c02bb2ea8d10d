// A synthetic calibration problem with a known answer, for tests and benchmarks: a planar
// drive with turns and speed changes (and the accelerometer's exact specific force, g = 9.81
// m/s²), landmarks on and above the ground, observations
// projected with the true rig and time offset (optionally with noise), and an initial rig
// perturbed from the truth. Deterministic for a given seed.
#pragma once

#include <cstdint>

#include "roughlabel/calibration/calibrator.h"

namespace roughlabel::calibration {

struct SyntheticOptions {
  uint64_t seed = 1;
  double duration_s = 12.0;
  double imu_rate_hz = 200.0;
  double camera_rate_hz = 10.0;
  int num_landmarks = 600;
  double pixel_noise_px = 0.0;
  double depth_noise_per_m2 = 0.0;  // depth noise sigma = k z²
  // Truth.
  double time_offset_s = 0.03;
  double speed_scale = 1.0;      // measured speed = true speed / scale
  double gyro_bias_radps = 0.0;  // measured yaw rate = true + bias
  // Initial (nominal) rig errors.
  double rotation_error_rad = 0.035;  // about a fixed oblique axis
  double position_error_m = 0.05;     // in x and y (and z when perturb_height)
  bool perturb_height = false;
  double initial_time_offset_s = 0.0;
  bool ground_planes = false;    // add exact per-keyframe ground-plane measurements
  bool constant_motion = false;  // constant speed and yaw rate (hides the time offset)
  // Body roll and pitch (suspension): A sin(2π f t + phase) each, f = 0.7 and 1.1 Hz; the
  // gyro then measures the body rates of R = Rz(θ) Ry(pitch) Rx(roll) exactly.
  double body_tilt_amplitude_rad = 0.0;
  // A constant lean added to the body roll and pitch (a loaded or leaning vehicle); the level
  // prior alone would fold it into the camera's roll and pitch.
  double body_lean_roll_rad = 0.0;
  double body_lean_pitch_rad = 0.0;

  // Durations and rates > 0, noise levels >= 0, at least 3 landmarks.
  Status Check() const;
};

struct SyntheticSession {
  CalibrationProblem problem;  // initial_rig = the perturbed rig
  Rig truth;
  Path truth_poses_at_keyframes;  // true poses at the keyframes' true IMU times
  // True (roll, pitch) at the keyframe variables' time, stamp + initial_time_offset_s (rad).
  std::vector<Eigen::Vector2d> truth_tilt_at_keyframes;
  std::vector<MotionSample> true_motion;
};

SyntheticSession MakeSyntheticSession(const SyntheticOptions& options);

// The camera used by the synthetic problems: 1024x544, f = 600 px.
PinholeCamera SyntheticCamera();
// A forward-looking camera 1.5 m ahead of and 0.3 m above the robot origin, pitched down 10°.
Eigen::Isometry3d SyntheticCamFromRobot();

}  // namespace roughlabel::calibration
