#include "roughlabel/pipeline/demo.h"

#include <cstdio>
#include <iostream>
#include <sstream>

#include "roughlabel/io/files.h"
#include "roughlabel/pipeline/compare_labels.h"
#include "roughlabel/pipeline/evaluate_dirs.h"
#include "roughlabel/pipeline/label_session.h"
#include "roughlabel/pipeline/simulate_session.h"

namespace roughlabel::pipeline {

namespace {

constexpr int kNoInformation = 4;  // coarse classes

std::string Percent(double fraction) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%6.2f %%", 100.0 * fraction);
  return buffer;
}

StatusOr<DemoRow> LabelAndScore(const std::string& name, const LabelOptions& label_options,
                                const std::string& session_dir, const DemoOptions& demo) {
  std::cerr << "demo: labeling with the " << name << " ...\n";
  ROUGHLABEL_ASSIGN_OR_RETURN(const LabelSummary summary, LabelSession(label_options));
  DemoRow row;
  row.name = name;
  row.label_dir = label_options.out_dir;
  row.frames_labeled = summary.frames_labeled;
  if (demo.p2p) {
    EvaluateOptions eval;
    eval.gt_dir = session_dir;  // resolves to truth/terrain_p2p_class
    eval.pred_dir = label_options.out_dir;
    eval.pred_subdir = "labels_p2p";
    eval.allow_unpaired = true;              // frames without labels have no p2p file
    eval.confusion.skip_unpredicted = true;  // score the p2p value where it was computed
    ROUGHLABEL_ASSIGN_OR_RETURN(const EvaluationResult result, EvaluateDirectories(eval));
    row.p2p_global_acc = result.metrics.global_accuracy.value_or(-1.0);
    row.p2p_mean_iou = result.metrics.mean_iou.value_or(-1.0);
  }
  return row;
}

}  // namespace

StatusOr<DemoSummary> RunDemo(const DemoOptions& options) {
  DemoSummary summary;
  summary.out_dir = options.out_dir;
  ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(options.out_dir));
  const std::string session = options.out_dir + "/session";

  std::cerr << "demo: simulating a " << options.duration_s << " s drive (seed " << options.seed
            << ") ...\n";
  SimulationOptions sim;
  sim.out_dir = session;
  sim.sim.seed = options.seed;
  sim.sim.drive.duration_s = options.duration_s;
  sim.overwrite = true;
  ROUGHLABEL_ASSIGN_OR_RETURN(const SimulationSummary simulated, SimulateSession(sim));
  std::cerr << FormatSimulationSummary(simulated) << "\n";

  LabelOptions base;
  base.bag_path = simulated.bag_path;
  base.p2p = options.p2p;
  base.threads = options.threads;
  base.progress = false;
  base.command_line = "roughlabel demo";

  LabelOptions truth = base;
  truth.rig_path = session + "/truth/rig.yaml";
  truth.trajectory_path = session + "/truth/trajectory.csv";
  truth.out_dir = options.out_dir + "/labels_truth";
  ROUGHLABEL_ASSIGN_OR_RETURN(DemoRow truth_row,
                              LabelAndScore("true rig + trajectory", truth, session, options));

  LabelOptions nominal = base;
  nominal.rig_path = session + "/rig_nominal.yaml";
  nominal.out_dir = options.out_dir + "/labels_nominal";
  ROUGHLABEL_ASSIGN_OR_RETURN(DemoRow nominal_row,
                              LabelAndScore("nominal rig", nominal, session, options));

  std::vector<DemoRow> rows = {nominal_row};
  summary.calibration_note = "calibration: not run (--calibrate=false)";
  rows.push_back(truth_row);

  for (DemoRow& row : rows) {
    ROUGHLABEL_ASSIGN_OR_RETURN(
        const LabelAgreement agreement,
        CompareLabelSets(row.label_dir, truth.out_dir, "labels_imu", kNoInformation));
    row.imu_agreement = agreement.agreement();
  }
  summary.rows = rows;
  summary.overlays_dir = nominal.out_dir + "/overlays";

  std::ostringstream report;
  report << "\nroughlabel demo: " << simulated.images << " frames, " << options.duration_s
         << " s simulated drive, seed " << options.seed << "\n\n";
  report << "labels made from            frames  IMU labels = truth-rig labels   p2p vs true "
            "terrain (acc / mIoU)\n";
  for (const DemoRow& row : summary.rows) {
    char line[256];
    std::snprintf(line, sizeof(line), "%-27s %6d  %28s   ", row.name.c_str(), row.frames_labeled,
                  Percent(row.imu_agreement).c_str());
    report << line;
    if (row.p2p_global_acc >= 0) {
      report << Percent(row.p2p_global_acc) << " / " << Percent(row.p2p_mean_iou);
    } else {
      report << "-";
    }
    report << "\n";
  }
  report << "\n" << summary.calibration_note << "\n";
  report << "IMU agreement: pixels with the same class / pixels labeled by either set.\n";
  report << "overlays: " << summary.overlays_dir << " (nominal), " << truth.out_dir
         << "/overlays (truth)\n";
  summary.report = report.str();
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(options.out_dir + "/report.txt", summary.report));
  return summary;
}

}  // namespace roughlabel::pipeline
