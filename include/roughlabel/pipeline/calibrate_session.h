// `roughlabel calibrate` (SPEC §8): per-session calibration of cam_from_robot, the
// camera-IMU time offset and the dead-reckoned path from the session's own images, depth, IMU
// and odometry. Reads the bag (io), feeds the front end (calibration/session_front_end.h) and
// runs the factor graph (calibration), writes the calibration YAML, the corrected trajectory
// CSV and a report (text + JSON, calibration_report.h).
#pragma once

#include <string>
#include <vector>

#include "roughlabel/calibration/calibrator.h"
#include "roughlabel/calibration/session_front_end.h"
#include "roughlabel/core/rig.h"
#include "roughlabel/core/status.h"
#include "roughlabel/geometry/stereo_depth.h"
#include "roughlabel/pipeline/calibration_report.h"

namespace roughlabel::pipeline {

struct CalibrateSessionOptions {
  std::string bag_path;
  std::string rig_path;
  std::string out_path;             // the calibration YAML (C.yaml)
  std::string trajectory_out_path;  // "" = <dir of out_path>/trajectory.csv
  std::string report_out_prefix;    // "" = <dir of out_path>/calibration_report (.txt, .json)
  // Topic overrides ("" = the rig file's).
  RigTopics topics_override{"", "", "", "", "", "", ""};

  // The front end (tracks, keyframes, coarse offset, refusals) and the factor graph. The
  // front end's fit_ground_planes follows solver.use_ground_plane, and the gyro noise weights
  // only the gyro rotation factors (solver.gyro_rotation_factor with the body tilt).
  calibration::FrontEndOptions front_end;
  calibration::CalibrationOptions solver;
  // Sensor streams and IMU mounting, as for `label` (trajectory/stream_check.h,
  // imu/mounting_check.h); when the solved calibration is refused (calibration_report.h).
  trajectory::StreamCheckOptions streams;
  imu::ImuMountingOptions imu_mounting;
  CalibrationVerdictOptions verdict;
  // Depth from a stereo pair when the rig names a right image and no depth topic (issue 18).
  geometry::StereoMatcherOptions stereo;
  // Diagnostics: image vs gyro yaw increments at the nominal offset (t0,t1,image,gyro).
  std::string debug_yaw_csv_path;

  // Every field, by its path (`front_end.features.window_px`, `solver.pixel_sigma_px`).
  Status Check() const;
};

// A calibration whose verdict is not "usable" is an error naming the reason; the reports
// (text, JSON, keyframes) are still written so the user can see why, but neither the
// calibration YAML nor the trajectory is.
StatusOr<CalibrateSessionSummary> CalibrateSession(const CalibrateSessionOptions& options);

}  // namespace roughlabel::pipeline
