// `roughlabel ablate`: the same sessions labeled under many variants (each a gflags flagfile of
// label and calibrate flags), every (session, variant) scored against a reference, and the
// results as a table and plots (docs/ablate.md). Each variant is one `roughlabel batch` run in
// DIR/runs/<variant>/ whose calibrations and frames are shared through DIR/cache/, so a
// calibration is made once per session and calibration flags, and a rerun recomputes only what
// changed.
//
//   DIR/sessions/seed_<n>/      simulated sessions (--simulate_seeds), with their truth
//   DIR/runs/<variant>/         the variant's batch (labels per session)
//   DIR/reference/<checksum>/   truth reference labels: the variant's labeling (filter, window,
//                               classes, p2p) from the true rig, trajectory and time alignment
//   DIR/rigs/<variant>/         rigs with injected errors
//   DIR/results.csv             session, variant, metric, value
//   DIR/results.md              variants x metrics, mean +- sd over sessions, best in bold
//   DIR/plots/<metric>.png      a bar chart per metric; sweep_<metric>.png against sweep_x
#pragma once

#include <map>
#include <string>
#include <vector>

#include "roughlabel/core/status.h"
#include "roughlabel/evaluation/ablation_table.h"
#include "roughlabel/io/session_list.h"
#include "roughlabel/pipeline/calibrate_session.h"
#include "roughlabel/pipeline/label_session.h"
#include "roughlabel/pipeline/simulate_session.h"

namespace roughlabel::pipeline {

enum class VariantRig { kNominal, kTruth };  // the session's rig file | the simulator's truth
enum class VariantTrajectory { kDeadReckoning, kTruth };

struct AblationVariant {
  std::string name;    // a safe folder name (io::CheckSessionName), unique
  std::string source;  // the flagfile it came from (reports)
  // Templates: the batch fills in each session's bag, rig, outputs. `label.flags` and
  // `calibrate_flags` are what the cached steps are compared on.
  LabelOptions label;
  CalibrateSessionOptions calibration;
  std::map<std::string, std::string> calibrate_flags;
  bool calibrate = false;
  VariantRig rig = VariantRig::kNominal;
  VariantTrajectory trajectory = VariantTrajectory::kDeadReckoning;
  // Errors injected into the rig the labels are made with (no calibration): the time offset
  // gains time_offset_error_s and cam_from_robot is turned by rotation_error_deg about the
  // camera's x axis (a pitch error: labels slide up or down the image), x_cam' = R_x x_cam.
  double time_offset_error_s = 0.0;
  double rotation_error_deg = 0.0;
  // A point of the sweep line (the experiment injects errors); other variants are marked
  // points on the sweep plots.
  bool sweep_member = false;
};

struct AblateOptions {
  std::vector<io::SessionEntry> sessions;  // recorded sessions (no truth), may be empty
  std::vector<int> simulate_seeds;         // simulated sessions, DIR/sessions/seed_<n>
  SimulationOptions simulation;            // their template (out_dir and seed are set per seed)
  std::map<std::string, std::string> simulation_flags;  // what a cached simulation is compared on
  std::vector<AblationVariant> variants;                // in report order
  // "truth": the reference labels of simulated sessions (see above); or a variant's name: its
  // labels are the reference of every other variant's (recorded sessions need this).
  std::string reference = "truth";
  // A metric (e.g. "time_offset_error_ms") to plot every other metric against: sweep plots.
  std::string sweep_x;
  std::string out_dir;
  // Where results.csv, results.md and plots/ go ("" = out_dir): experiments over the same
  // sessions share out_dir's runs and caches and keep their own results.
  std::string results_dir;
  int jobs = 1;     // sessions labeled at once
  int threads = 0;  // label threads of the whole run, 0 = every core
  bool progress = true;
  std::string command_line;  // for results.md

  // Variants and sessions present, names safe and unique, the reference a variant or "truth"
  // (which needs a simulated session), truth rigs and trajectories only with simulated sessions
  // only, errors injected only without calibration, sweep_x a known metric.
  Status Check() const;
};

// The metrics, in report order (name, better, description).
const std::vector<evaluation::AblationMetric>& AblationMetrics();

struct AblationSummary {
  std::vector<std::string> sessions;  // names, in order
  std::vector<evaluation::AblationValue> values;
  evaluation::AblationTable table;
  // Per variant: "name: k of n sessions ok" lines, and the failed sessions' reasons.
  std::vector<std::string> failures;
  std::string results_csv, results_md, plots_dir;
  double seconds = 0.0;
};

// Runs every (session, variant), scores and writes the results. Errors are for the run as a
// whole (bad options, a failed simulation, unwritable outputs); a failed session of a variant
// has no values and is listed in `failures`.
StatusOr<AblationSummary> RunAblation(const AblateOptions& options);

}  // namespace roughlabel::pipeline
