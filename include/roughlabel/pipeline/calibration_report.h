// What `roughlabel calibrate` reports (SPEC §8): the session summary and its formats: the
// text report, the JSON report, the sections of C.yaml after the rig keys, and the solved
// keyframe states as CSV. Formatting only: calibrate_session.cc writes the files.
#pragma once

#include <string>

#include "roughlabel/calibration/calibrator.h"
#include "roughlabel/calibration/session_front_end.h"
#include "roughlabel/core/rig.h"
#include "roughlabel/core/status.h"
#include "roughlabel/imu/mounting_check.h"
#include "roughlabel/trajectory/stream_check.h"

namespace roughlabel::pipeline {

struct CalibrateSessionSummary {
  std::string bag_path, rig_path, out_path, trajectory_path, report_txt_path, report_json_path;
  std::string keyframes_path;  // <report prefix>_keyframes.csv: the solved keyframe states
  Rig initial_rig;
  Rig calibrated_rig;
  calibration::FrontEndSummary front_end;  // images, tracks, keyframes, coarse offset, noise
  calibration::CalibrationResult result;   // keyframe poses on the bag's clock
  trajectory::StreamHealth imu_health, odom_health;  // non-finite samples dropped, gaps
  imu::GravityDirection imu_gravity;                 // mean specific force, robot frame
  // "usable", or "failed: <why>; <what to do>" (CalibrationVerdict); C.yaml is written only
  // when usable.
  std::string verdict;
  int trajectory_samples = 0;
  double front_end_time_s = 0.0;
  double total_time_s = 0.0;
};

// "data" (the data determined the parameter: posterior sigma well below the prior's),
// "prior" (only the prior did) or "unknown" (no posterior sigma): the one verdict of the
// text, JSON and YAML reports.
std::string ParameterVerdict(const calibration::ParameterEstimate& parameter);

// When a solved calibration is not used (docs/decisions.md, "Reliability: sensor streams and
// calibration verdicts").
struct CalibrationVerdictOptions {
  // The camera rotation / position moved from the nominal rig by more than this many of the
  // rig's prior sigmas (sigmas.rotation_rad, sigmas.translation_m): implausible.
  double max_rotation_prior_sigmas = 5.0;
  double max_translation_prior_sigmas = 5.0;
  // Reprojection RMS after the solve above this: the model does not fit the images.
  double max_reprojection_rms_px = 3.0;

  // All > 0 and finite.
  Status Check() const;
};

// "usable" unless the solve did not converge (Ceres's termination is not CONVERGENCE, e.g.
// NO_CONVERGENCE at the iteration limit), a value or standard deviation is not finite, the
// covariance failed, or the result is implausible (CalibrationVerdictOptions); then
// "failed: <reason>".
std::string CalibrationVerdict(const CalibrateSessionSummary& summary,
                               const CalibrationVerdictOptions& options);

std::string FormatCalibrationReport(const CalibrateSessionSummary& summary);
std::string CalibrationReportJson(const CalibrateSessionSummary& summary);
// The sections written after the rig keys in C.yaml: std_devs, observability, calibration.
std::string CalibrationExtraYaml(const CalibrateSessionSummary& summary);
// One row per keyframe: the solved planar pose (IMU clock), and with the body-tilt model the
// height above the first keyframe and the body roll and pitch (R = Rz(theta) Ry(pitch) Rx(roll)).
std::string KeyframeStatesCsv(const calibration::CalibrationResult& result);

}  // namespace roughlabel::pipeline
