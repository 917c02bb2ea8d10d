// The re-anchoring warm start (Calibrate's second pass): the first pass's estimates carried
// from the keyframe variables' old IMU times (stamp + the initial offset) to the new ones
// (stamp + the solved offset) by the motion model (motion_model.h). Internal to the calibrator.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "roughlabel/calibration/calibrator.h"

namespace roughlabel::calibration::internal {

// Initial values for a solve instead of dead reckoning and depth.
struct WarmStart {
  Eigen::Isometry3d robot_from_cam = Eigen::Isometry3d::Identity();
  std::vector<std::array<double, 3>> poses, tilts, velocities;  // per keyframe
  std::array<double, 2> motion = {1.0, 0.0}, tilt_bias = {0.0, 0.0};
  std::array<double, 3> accel_bias = {0.0, 0.0, 0.0};
  // Per track (CalibrationProblem::tracks), the solved landmark; NaN where there was none.
  std::vector<std::array<double, 3>> landmarks;
};

// The first pass's result `r` carried to stamp + r.time_offset_s: poses by CarryPlanar, roll,
// pitch and height by CarryTilt, velocities and heights (with the accelerometer) by the
// preintegrated accelerometer, landmarks kept.
WarmStart CarryToSolvedOffset(const CalibrationProblem& problem, const CalibrationOptions& options,
                              const CalibrationResult& r,
                              std::vector<std::array<double, 3>> landmarks);

}  // namespace roughlabel::calibration::internal
