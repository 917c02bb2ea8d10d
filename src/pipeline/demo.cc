#include "roughlabel/pipeline/demo.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "roughlabel/core/options_check.h"
#include "roughlabel/io/files.h"
#include "roughlabel/io/label_layout.h"
#include "roughlabel/io/output_dir.h"
#include "roughlabel/io/rig_io.h"
#include "roughlabel/pipeline/calibrate_session.h"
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

// "labels made from" and the range bins' names, each `width` characters wide, then "all".
std::string RangeBinHeader(int width) {
  std::string out = "labels made from               ";
  for (int b = 0; b < evaluation::kFootprintBins; ++b) {
    std::string name = evaluation::FootprintBinName(b) + " m";
    name.resize(std::max<size_t>(name.size(), width), ' ');
    out += name;
  }
  return out + "all\n";
}

StatusOr<DemoRow> LabelAndScore(const std::string& name, const LabelOptions& label_options,
                                const std::string& session_dir, const DemoOptions& demo) {
  std::cerr << "demo: labeling with the " << name << " ...\n";
  ROUGHLABEL_ASSIGN_OR_RETURN(const LabelSummary summary, LabelSession(label_options));
  DemoRow row;
  row.name = name;
  row.label_dir = label_options.out_dir;
  row.frames_labeled = summary.frames_labeled;
  if (demo.p2p && label_options.p2p) {
    ROUGHLABEL_ASSIGN_OR_RETURN(const EvaluationResult result,
                                EvaluateP2PLabels(session_dir, label_options.out_dir));
    row.p2p_mean_iou = result.metrics.mean_iou.value_or(-1.0);
    row.p2p_class_avg_acc = result.metrics.class_average_accuracy.value_or(-1.0);
    if (result.coverage) row.p2p_coverage = result.coverage->fraction().value_or(-1.0);
  }
  if (HasFootprintInputs(session_dir, label_options.out_dir)) {
    ROUGHLABEL_ASSIGN_OR_RETURN(
        row.footprint,
        EvaluateFootprint(session_dir, label_options.out_dir, EvaluateOptions{}.vehicle_width_m));
  }
  if (HasFeltInputs(session_dir, label_options.out_dir)) {
    const EvaluateOptions defaults;
    ROUGHLABEL_ASSIGN_OR_RETURN(
        row.felt, EvaluateFelt(session_dir, label_options.out_dir,
                               {0.5 * defaults.vehicle_width_m, 0.5 * defaults.vehicle_length_m}));
  }
  return row;
}

// An earlier demo's files are replaced only with --overwrite, and only they: the session is
// simulated anew, so its label folders would not resume. Every other file in DIR is kept.
Status PrepareDemoFolder(const DemoOptions& options) {
  ROUGHLABEL_RETURN_IF_ERROR(io::CheckWritableDirectory(options.out_dir, "`out_dir`"));
  const io::OutputLayout layout = DemoLayout();
  ROUGHLABEL_ASSIGN_OR_RETURN(const io::OutputDirScan scan,
                              io::ScanOutputDir(options.out_dir, layout));
  if (!scan.owned.empty()) {
    if (!options.overwrite) {
      return Status::Error("`out_dir` " + options.out_dir + " holds an earlier demo (" +
                           scan.owned.front() + (scan.owned.size() > 1 ? ", ..." : "") +
                           "); choose another --out or pass --overwrite (replaces only the "
                           "demo's own files)");
    }
    ROUGHLABEL_RETURN_IF_ERROR(io::RemoveOwnedOutputs(options.out_dir, layout));
  }
  return io::MakeDirectories(options.out_dir);
}

}  // namespace

io::OutputLayout DemoLayout() {
  io::OutputLayout layout;
  layout.Nested("session", SimulationLayout());
  for (const char* labels : {"labels_nominal", "labels_calibrated", "labels_truth",
                             "labels_calibrated_metric", "labels_truth_metric"}) {
    layout.Nested(labels, io::LabelDirLayout());
  }
  for (const char* file :
       {"calibration.yaml", "calibrated_trajectory.csv", "calibration_report.txt",
        "calibration_report.json", "calibration_report_keyframes.csv", "report.txt"}) {
    layout.File(file);
  }
  return layout;
}

Status DemoOptions::Check() const {
  if (out_dir.empty()) return Status::Error("`out_dir` is required");
  ROUGHLABEL_CHECK_FIELD(InRange(duration_s, 8.0, 3600.0), "duration_s", "in [8, 3600] s",
                         duration_s);
  ROUGHLABEL_CHECK_FIELD(InRange(threads, 1, kMaxThreads), "threads",
                         "in 1.." + std::to_string(kMaxThreads), threads);
  return Status::Ok();
}

StatusOr<DemoSummary> RunDemo(const DemoOptions& options) {
  ROUGHLABEL_RETURN_IF_ERROR(options.Check());
  DemoSummary summary;
  summary.out_dir = options.out_dir;
  ROUGHLABEL_RETURN_IF_ERROR(PrepareDemoFolder(options));
  const std::string session = options.out_dir + "/session";

  std::cerr << "demo: simulating a " << options.duration_s << " s drive (seed " << options.seed
            << ") ...\n";
  SimulationOptions sim;
  sim.out_dir = session;
  sim.sim.seed = options.seed;
  sim.sim.drive.duration_s = options.duration_s;
  sim.sim.render.threads = options.threads;  // same output; the p2p truth is ~1 s CPU a frame
  if (options.quick) {
    sim.sim.camera = PinholeCamera{256, 136, 150.0, 150.0, 127.5, 67.5};
    sim.sim.label_rows = 75;
  }
  ROUGHLABEL_ASSIGN_OR_RETURN(const SimulationSummary simulated, SimulateSession(sim));
  // Read back only to report the calibration's error; nothing else in the demo sees truth
  // except the truth-labeled row.
  ROUGHLABEL_ASSIGN_OR_RETURN(const Rig simulated_truth_rig,
                              io::LoadRig(session + "/truth/rig.yaml"));
  std::cerr << FormatSimulationSummary(simulated) << "\n";

  LabelOptions base;
  base.bag_path = simulated.bag_path;
  base.p2p = options.p2p;
  base.threads = options.threads;
  base.progress = false;
  base.command_line = "roughlabel demo";
  base.write_label_time = true;  // for the felt precision
  if (options.quick) {
    base.labeler.start_width_px = 181;
    base.labeler.max_label_rows = 75;
  }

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
  // The same labels with the metric footprint (issue 20): only for the footprint table, as
  // their agreement with the thesis-shaped truth-rig labels would measure the shape.
  const auto add_metric_row = [&](const std::string& name, LabelOptions metric,
                                  const std::string& dir) -> Status {
    metric.labeler.footprint = labeling::Footprint::kMetric;
    metric.p2p = false;
    metric.out_dir = options.out_dir + "/labels_" + dir + "_metric";
    ROUGHLABEL_ASSIGN_OR_RETURN(
        DemoRow row, LabelAndScore(name + ", metric footprint", metric, session, options));
    summary.footprint_rows.push_back(std::move(row));
    return Status::Ok();
  };
  summary.calibration_note = "calibration: not run (--demo_calibrate=false)";
  if (options.calibrate) {
    std::cerr << "demo: calibrating the rig from the bag ...\n";
    CalibrateSessionOptions calib;
    calib.bag_path = simulated.bag_path;
    calib.rig_path = nominal.rig_path;
    calib.out_path = options.out_dir + "/calibration.yaml";
    calib.trajectory_out_path = options.out_dir + "/calibrated_trajectory.csv";
    calib.report_out_prefix = options.out_dir + "/calibration_report";
    calib.solver.ceres.num_threads = options.threads;
    const auto calibrated = CalibrateSession(calib);
    if (!calibrated.ok()) {
      // The demo goes on without it: calibration refusing a session is a result too.
      summary.calibration_note = "calibration refused: " + calibrated.status().message();
    } else {
      const Rig& truth_rig = simulated_truth_rig;
      const Rig& est = calibrated->calibrated_rig;
      const Eigen::AngleAxisd rotation_error(truth_rig.cam_from_robot.linear().transpose() *
                                             est.cam_from_robot.linear());
      const Eigen::AngleAxisd nominal_rotation_error(
          truth_rig.cam_from_robot.linear().transpose() *
          calibrated->initial_rig.cam_from_robot.linear());
      char note[512];
      std::snprintf(note, sizeof(note),
                    "calibration (%.1f s): time offset %+.4f s (truth %+.4f s); camera rotation "
                    "error %.3f deg (nominal rig: %.3f deg); reprojection RMS %.2f -> %.2f px",
                    calibrated->total_time_s, est.time_offset_s, truth_rig.time_offset_s,
                    rotation_error.angle() * 180.0 / M_PI,
                    nominal_rotation_error.angle() * 180.0 / M_PI,
                    calibrated->result.initial_reprojection_rms_px,
                    calibrated->result.final_reprojection_rms_px);
      summary.calibration_note = note;
      LabelOptions with_calibration = base;
      with_calibration.rig_path = nominal.rig_path;
      with_calibration.calibration_path = calib.out_path;
      with_calibration.trajectory_path = calibrated->trajectory_path;
      with_calibration.out_dir = options.out_dir + "/labels_calibrated";
      ROUGHLABEL_ASSIGN_OR_RETURN(DemoRow calibrated_row,
                                  LabelAndScore("calibration", with_calibration, session, options));
      rows.push_back(calibrated_row);
      ROUGHLABEL_RETURN_IF_ERROR(add_metric_row("calibration", with_calibration, "calibrated"));
    }
  }
  rows.push_back(truth_row);
  ROUGHLABEL_RETURN_IF_ERROR(add_metric_row("true rig", truth, "truth"));

  for (DemoRow& row : rows) {
    ROUGHLABEL_ASSIGN_OR_RETURN(
        const LabelAgreement agreement,
        CompareLabelSets(row.label_dir, truth.out_dir, io::kLabelsImuDir, kNoInformation));
    row.imu_agreement = agreement.agreement();
  }
  summary.rows = rows;
  summary.overlays_dir = io::LabelLayout(nominal.out_dir).Path(io::kOverlaysDir);

  std::ostringstream report;
  report << "\nroughlabel demo: " << simulated.images << " frames, " << options.duration_s
         << " s simulated drive, seed " << options.seed << "\n\n";
  report << "labels made from            frames  IMU labels = truth-rig labels   p2p inside the "
            "labels: mIoU / class avg / coverage\n";
  for (const DemoRow& row : summary.rows) {
    char line[256];
    std::snprintf(line, sizeof(line), "%-27s %6d  %28s   ", row.name.c_str(), row.frames_labeled,
                  Percent(row.imu_agreement).c_str());
    report << line;
    if (row.p2p_mean_iou >= 0) {
      report << Percent(row.p2p_mean_iou) << " / " << Percent(row.p2p_class_avg_acc) << " / "
             << Percent(row.p2p_coverage);
    } else {
      report << "-";
    }
    report << "\n";
  }
  report << "\nfootprint precision / recall (%; a label on ground within "
         << EvaluateOptions{}.vehicle_width_m / 2 << " m of the driven centreline), per range:\n";
  report << RangeBinHeader(14);
  std::vector<DemoRow> footprint_rows = summary.rows;
  footprint_rows.insert(footprint_rows.end(), summary.footprint_rows.begin(),
                        summary.footprint_rows.end());
  for (const DemoRow& row : footprint_rows) {
    if (!row.footprint) continue;
    char line[64];
    std::snprintf(line, sizeof(line), "%-30s ", row.name.c_str());
    report << line;
    auto cell = [&](const evaluation::FootprintCell& c) {
      auto pct = [](const std::optional<double>& x) {
        char b[16];
        if (!x) return std::string("  -");
        std::snprintf(b, sizeof(b), "%5.1f", 100.0 * *x);
        return std::string(b);
      };
      char b[32];
      std::snprintf(b, sizeof(b), "%s/%s   ", pct(c.precision()).c_str(), pct(c.recall()).c_str());
      return std::string(b);
    };
    for (const evaluation::FootprintCell& c : row.footprint->bins) report << cell(c);
    report << cell(row.footprint->All()) << "\n";
  }
  report << "\nfelt precision (%; a label on the ground under the vehicle, "
         << EvaluateOptions{}.vehicle_length_m << " m x " << EvaluateOptions{}.vehicle_width_m
         << " m, when its path point was driven), per range:\n";
  report << RangeBinHeader(9);
  for (const DemoRow& row : footprint_rows) {
    if (!row.felt) continue;
    char line[64];
    std::snprintf(line, sizeof(line), "%-30s ", row.name.c_str());
    report << line;
    auto cell = [](const evaluation::FeltCell& c) {
      char b[16];
      if (const auto p = c.precision()) {
        std::snprintf(b, sizeof(b), "%5.1f    ", 100.0 * *p);
      } else {
        std::snprintf(b, sizeof(b), "  -      ");
      }
      return std::string(b);
    };
    for (const evaluation::FeltCell& c : row.felt->bins) report << cell(c);
    report << cell(row.felt->All()) << "\n";
  }
  report << "\n" << summary.calibration_note << "\n";
  report << "IMU agreement: pixels with the same class / pixels labeled by either set.\n";
  report << "overlays: " << summary.overlays_dir << " (nominal), "
         << io::LabelLayout(truth.out_dir).Path(io::kOverlaysDir) << " (truth)\n";
  summary.report = report.str();
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(options.out_dir + "/report.txt", summary.report));
  return summary;
}

}  // namespace roughlabel::pipeline
