// The scores of one (session, variant) of `roughlabel ablate`. Internal to the pipeline.
#pragma once

#include <string>
#include <vector>

#include "roughlabel/core/rig.h"
#include "roughlabel/core/status.h"
#include "roughlabel/evaluation/ablation_table.h"

namespace roughlabel::pipeline {

struct ScoreInputs {
  std::string session, variant;
  std::string labels_dir;         // the variant's `label` output
  std::string reference_dir;      // the reference labels ("" = none)
  std::string sim_dir;            // the simulated session ("" = recorded: no truth)
  bool p2p = false;               // the variant wrote p2p labels
  bool categorical = true;        // the variant wrote class PNGs (not continuous)
  int no_information = 4;         // their unlabeled value (imu::NoInformationValue)
  const Rig* used_rig = nullptr;  // the rig the labels were made with (calibrated or injected)
  int frames = 0, labeled_frames = 0;
};

// Every metric of AblationMetrics() that the inputs allow:
//   labeled_frames_pct   100 labeled / seen frames
//   imu_agreement_pct    100 x pixels of equal class / pixels labeled by either (vs reference)
//   imu_terrain_eta2     evaluation::TerrainEta2 of the metric.csv samples on one surface
//                        (all of the footprint on it: origin and both axles), moving > 1 m/s,
//                        not in the first or last 0.5 s (edge windows); joined by IMU stamp
//   footprint_precision_pct, footprint_recall_pct   evaluate's footprint precision / recall
//                        over all range bins (evaluate_dirs.h, the default vehicle width)
//   p2p_mean_iou_pct, p2p_class_avg_acc_pct   p2p labels vs truth/terrain_p2p_class where a
//                        p2p value was computed (EvaluateP2PLabels)
//   p2p_coverage_pct     100 x IMU-labeled pixels with a p2p class / IMU-labeled pixels
//   rotation_error_deg, translation_error_cm, time_offset_error_ms   |used rig - true rig|
// Errors name the file (unreadable labels, a CSV without its columns).
StatusOr<std::vector<evaluation::AblationValue>> ScoreSessionVariant(const ScoreInputs& in);

}  // namespace roughlabel::pipeline
