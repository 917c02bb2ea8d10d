// The planned drive: a planar path with a speed profile (10-40 km/h, accelerations, braking)
// and turns of varying rate, sampled at the simulation step. The world's trail is laid along
// it, and the vehicle model follows it (SPEC §11).
#pragma once

#include <cstddef>
#include <vector>

#include "roughlabel/core/status.h"
#include "roughlabel/sim/random.h"

namespace roughlabel::sim {

struct DriveOptions {
  double duration_s = 20.0;  // recorded part of the drive
  double lookahead_s = 6.0;  // planned beyond the end, so the last frames see a trail ahead
  double rest_s = 1.0;       // standing still at the start (IMU at rest, bias observable)
  double step_s = 0.001;     // simulation step
  double min_speed_mps = 10.0 / 3.6;
  double max_speed_mps = 40.0 / 3.6;
  double hold_min_s = 3.0;  // a speed target is held this long (uniform between min, max)
  double hold_max_s = 6.0;
  double max_accel_mps2 = 1.5;
  double max_brake_mps2 = 2.5;
  double accel_lag_s = 0.4;  // first-order lag of the acceleration (smooth jerk)
  double max_curvature_per_m = 1.0 / 25.0;
  double max_lateral_accel_mps2 = 2.5;
  double turn_min_s = 2.0;  // a curvature target is held this long
  double turn_max_s = 5.0;
  double straight_probability = 0.3;  // chance that a curvature target is 0
  double curvature_lag_s = 0.8;

  // Finite and in range (a drive of at most an hour, speeds up to 30 m/s).
  Status Check() const;
};

// Samples k = 0 .. size()-1 at t = k * step_s (t = 0: start of the recorded session), pose of
// the robot origin in the world frame (the session's dead-reckoning frame: starts at 0,0,0).
struct DrivePlan {
  double step_s = 0.001;
  std::vector<double> x_m, y_m, yaw_rad, speed_mps, accel_mps2, yaw_rate_radps;
  size_t size() const { return x_m.size(); }
};

DrivePlan PlanDrive(const DriveOptions& options, Rng& rng);

// Every `spacing_m` of arc length: (x, y, yaw, arc length). Used to lay the trail.
struct PathPoint {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0, s_m = 0.0;
};
std::vector<PathPoint> ResamplePath(const DrivePlan& plan, double spacing_m);

}  // namespace roughlabel::sim
