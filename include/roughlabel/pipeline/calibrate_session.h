// `roughlabel calibrate` (SPEC §8, issue 7): per-session calibration of cam_from_robot, the
// camera-IMU time offset and the dead-reckoned path from the session's own images, depth, IMU
// and odometry. Reads the bag (io), runs the front end and the factor graph (calibration),
// writes the calibration YAML, the corrected trajectory CSV and a report (text + JSON).
#pragma once

#include <string>
#include <vector>

#include "roughlabel/calibration/calibrator.h"
#include "roughlabel/calibration/features.h"
#include "roughlabel/calibration/ground_plane.h"
#include "roughlabel/calibration/keyframes.h"
#include "roughlabel/calibration/sensor_noise.h"
#include "roughlabel/calibration/time_offset_search.h"
#include "roughlabel/core/rig.h"
#include "roughlabel/core/status.h"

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
};

struct CalibrateSessionSummary {
  std::string bag_path, rig_path, out_path, trajectory_path, report_txt_path, report_json_path;
  std::string keyframes_path;  // <report prefix>_keyframes.csv: the solved keyframe states
  Rig initial_rig;
  Rig calibrated_rig;
  double duration_s = 0.0;
  int frames = 0;
  int frames_with_depth = 0;
  int keyframes = 0;
  int64_t tracks = 0;   // feature tracks started by the front end
  int tracks_used = 0;  // tracks seen in >= 2 keyframes
  calibration::FeatureTrackerStats front_end;
  int image_yaw_samples = 0;
  int ground_planes = 0;
  double coarse_time_offset_s = 0.0;
  double coarse_correlation = 0.0;
  // The odometry's white speed noise measured from the bag (0 samples: not measurable).
  calibration::WhiteNoiseEstimate speed_noise;
  bool speed_noise_used = false;               // it weighted the dead reckoning
  calibration::WhiteNoiseEstimate gyro_noise;  // the gyro's (rad/s), likewise
  bool gyro_noise_used = false;                // it weighted the gyro rotation factors
  calibration::CalibrationResult result;
  int trajectory_samples = 0;
  double front_end_time_s = 0.0;
  double total_time_s = 0.0;
};

StatusOr<CalibrateSessionSummary> CalibrateSession(const CalibrateSessionOptions& options);

std::string FormatCalibrationReport(const CalibrateSessionSummary& summary);
std::string CalibrationReportJson(const CalibrateSessionSummary& summary);
// The sections written after the rig keys in C.yaml: std_devs, observability, calibration.
std::string CalibrationExtraYaml(const CalibrateSessionSummary& summary);

}  // namespace roughlabel::pipeline
