// `roughlabel demo`: the whole chain on an embedded default, in about a minute.
//   1. simulate a short drive with ground truth (SPEC §11);
//   2. label it three ways: from rig_nominal.yaml (what a user has), from the calibration
//      that `calibrate` estimates from the bag, and from the true rig and trajectory;
//   3. compare: IMU labels against the truth-rig labels (agreement over pixels labeled by
//      either), point-to-plane labels against the true terrain classes (`evaluate`).
// Output tree: DIR/session (the simulated session), DIR/labels_{nominal,calibrated,truth},
// DIR/calibration.yaml, DIR/calibrated_trajectory.csv, DIR/report.txt.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "roughlabel/core/status.h"
#include "roughlabel/evaluation/felt_footprint.h"
#include "roughlabel/evaluation/footprint.h"
#include "roughlabel/io/output_dir.h"

namespace roughlabel::pipeline {

struct DemoOptions {
  std::string out_dir = "out/demo";
  double duration_s = 20.0;  // simulated drive (calibration needs turns: >= ~20 s)
  uint64_t seed = 1;
  bool p2p = true;        // point-to-plane labels too
  bool calibrate = true;  // estimate the rig from the bag and label with it
  int threads = 2;
  // Quarter resolution (256x136 px, f = 150 px, 75 label rows, 181 px start width): the
  // same chain in seconds, for the end-to-end test.
  bool quick = false;
  // DIR holding an earlier demo's files is refused unless set; then those files (DemoLayout)
  // are removed first. Other files in DIR are always kept.
  bool overwrite = false;

  // out_dir given, duration in [8, 3600] s (the calibration refuses shorter), threads 1..256.
  Status Check() const;
};

struct DemoRow {
  std::string name;  // "nominal rig", "calibrated", "true rig + trajectory"
  std::string label_dir;
  int frames_labeled = 0;
  double imu_agreement = 0.0;  // vs the truth-rig IMU labels, over pixels labeled by either
  // p2p labels vs the true terrain classes inside the labels (EvaluateP2PLabels; -1 = not
  // run): mean IoU, class-average accuracy, and the share of IMU-labeled pixels with a class.
  double p2p_mean_iou = -1;
  double p2p_class_avg_acc = -1;
  double p2p_coverage = -1;
  // Footprint precision / recall against the simulator's truth (issue 20, evaluate_dirs.h).
  std::optional<evaluation::FootprintCounts> footprint;
  // Felt precision (evaluation/felt_footprint.h): the demo labels with write_label_time.
  std::optional<evaluation::FeltCounts> felt;
};

struct DemoSummary {
  std::string out_dir;
  std::vector<DemoRow> rows;
  // Rows only in the footprint table: the calibration's labels with the metric footprint.
  std::vector<DemoRow> footprint_rows;
  std::string calibration_note;  // what calibration estimated, or why it was skipped
  std::string report;            // the table printed for people
  std::string overlays_dir;
};

// The files the demo writes in DIR (the tree above).
io::OutputLayout DemoLayout();

StatusOr<DemoSummary> RunDemo(const DemoOptions& options);

}  // namespace roughlabel::pipeline
