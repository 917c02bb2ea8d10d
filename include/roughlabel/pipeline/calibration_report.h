// What `roughlabel calibrate` reports (SPEC §8): the session summary and its formats: the
// text report, the JSON report, the sections of C.yaml after the rig keys, and the solved
// keyframe states as CSV. Formatting only: calibrate_session.cc writes the files.
#pragma once

#include <string>

#include "roughlabel/calibration/calibrator.h"
#include "roughlabel/calibration/session_front_end.h"
#include "roughlabel/core/rig.h"

namespace roughlabel::pipeline {

struct CalibrateSessionSummary {
  std::string bag_path, rig_path, out_path, trajectory_path, report_txt_path, report_json_path;
  std::string keyframes_path;  // <report prefix>_keyframes.csv: the solved keyframe states
  Rig initial_rig;
  Rig calibrated_rig;
  calibration::FrontEndSummary front_end;  // images, tracks, keyframes, coarse offset, noise
  calibration::CalibrationResult result;   // keyframe poses on the bag's clock
  int trajectory_samples = 0;
  double front_end_time_s = 0.0;
  double total_time_s = 0.0;
};

// "data" (the data determined the parameter: posterior sigma well below the prior's),
// "prior" (only the prior did) or "unknown" (no posterior sigma): the one verdict of the
// text, JSON and YAML reports.
std::string ParameterVerdict(const calibration::ParameterEstimate& parameter);

std::string FormatCalibrationReport(const CalibrateSessionSummary& summary);
std::string CalibrationReportJson(const CalibrateSessionSummary& summary);
// The sections written after the rig keys in C.yaml: std_devs, observability, calibration.
std::string CalibrationExtraYaml(const CalibrateSessionSummary& summary);
// One row per keyframe: the solved planar pose (IMU clock), and with the body-tilt model the
// height above the first keyframe and the body roll and pitch (R = Rz(theta) Ry(pitch) Rx(roll)).
std::string KeyframeStatesCsv(const calibration::CalibrationResult& result);

}  // namespace roughlabel::pipeline
