// `roughlabel calibrate` (SPEC §8): per-session calibration of cam_from_robot, the
// camera-IMU time offset and the dead-reckoned path from the session's own images, depth, IMU
// and odometry. Reads the bag (io), feeds the front end (calibration/session_front_end.h) and
// runs the factor graph (calibration), writes the calibration YAML, the corrected trajectory
// CSV and a report (text + JSON, calibration_report.h).
#pragma once

#include <string>
#include <vector>

#include "roughlabel/calibration/calibrator.h"
#include "roughlabel/calibration/features.h"
#include "roughlabel/calibration/ground_plane.h"
#include "roughlabel/calibration/keyframes.h"
#include "roughlabel/calibration/time_offset_search.h"
#include "roughlabel/core/rig.h"
#include "roughlabel/core/status.h"
#include "roughlabel/pipeline/calibration_report.h"

namespace roughlabel::pipeline {

struct CalibrateSessionOptions {
  std::string bag_path;
  std::string rig_path;
  std::string out_path;             // the calibration YAML (C.yaml)
  std::string trajectory_out_path;  // "" = <dir of out_path>/trajectory.csv
  std::string report_out_prefix;    // "" = <dir of out_path>/calibration_report (.txt, .json)
  // Topic overrides ("" = the rig file's).
  RigTopics topics_override{"", "", "", "", ""};

  calibration::FeatureTrackerOptions features;
  calibration::KeyframeOptions keyframes;
  calibration::CalibrationOptions solver;
  calibration::TimeOffsetSearchOptions search;
  bool coarse_time_offset_search = true;
  // Weight the dead reckoning by the odometry's white noise measured from the bag (false:
  // only solver.dr_speed_sigma_mps, the ablation of the fixed guess).
  bool measure_odometry_noise = true;
  // Weight the gyro rotation factors by the gyro's white noise measured from the bag (false:
  // solver.gyro_rate_sigma_radps and the floor alone).
  bool measure_gyro_noise = true;
  calibration::GroundPlaneOptions ground;  // used with solver.use_ground_plane
  int frame_step = 1;                      // use every n-th image
  int max_frames = 0;                      // 0 = all
  // Diagnostics: image vs gyro yaw increments at the nominal offset (t0,t1,image,gyro).
  std::string debug_yaw_csv_path;
  // Refusals (exit 1 with a reason instead of numbers that look fine).
  double min_duration_s = 8.0;
  double min_moving_speed_mps = 0.5;
  int min_keyframes = 10;
  int min_tracks = 50;

  // Every field but the solver's (field paths as here: `features.window_px`).
  Status Check() const;
};

StatusOr<CalibrateSessionSummary> CalibrateSession(const CalibrateSessionOptions& options);

}  // namespace roughlabel::pipeline
