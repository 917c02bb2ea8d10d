// The calibration problem as plain data (SPEC §8): the camera, the IMU/odometry motion, the
// keyframe stamps, the feature tracks with depth, and the initial rig. The front end
// (session_front_end.h) builds it; the factor graph (calibrator.h) solves it.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "roughlabel/calibration/propagation.h"
#include "roughlabel/core/camera.h"
#include "roughlabel/core/rig.h"

namespace roughlabel::calibration {

// One observation of a landmark in a keyframe.
struct TrackObservation {
  int keyframe = 0;  // index into CalibrationProblem::keyframe_stamps_s
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double depth_m = std::numeric_limits<double>::quiet_NaN();  // NaN: no valid depth
};
struct Track {
  std::vector<TrackObservation> observations;  // keyframe order
};

// A ground plane measured in a keyframe's depth image: n·x_cam + d = 0, |n| = 1, d > 0.
struct GroundPlaneMeasurement {
  int keyframe = 0;
  Eigen::Vector3d normal_cam = Eigen::Vector3d(0, -1, 0);
  double distance_m = 0.0;
};

struct CalibrationProblem {
  PinholeCamera camera;
  std::vector<MotionSample> motion;       // IMU clock
  std::vector<double> keyframe_stamps_s;  // camera clock, increasing
  std::vector<Track> tracks;
  std::vector<GroundPlaneMeasurement> ground_planes;  // used with use_ground_plane
  Rig initial_rig;  // cam_from_robot, time_offset_s (initial value), sigmas, path_height_m
  // Prior mean of the time offset (the rig file's); the initial value may differ (coarse
  // search). NaN: the initial rig's time_offset_s.
  double prior_time_offset_s = std::numeric_limits<double>::quiet_NaN();
  // White-noise density of the odometry's speed (m/s * s^0.5, EstimateSpeedNoise): the
  // dead-reckoned distance over dt then errs by density * sqrt(dt). NaN: unknown (only the
  // options' slowly varying part is used).
  double speed_noise_density = std::numeric_limits<double>::quiet_NaN();
  // White-noise density of the gyro (rad/s * s^0.5, robot axes, EstimateGyroNoise), which
  // weights the gyro rotation factors. NaN: unknown (only the options' slow part and floor).
  double gyro_noise_density = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace roughlabel::calibration
