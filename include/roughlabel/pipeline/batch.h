// `roughlabel batch`: calibrate and label every session of a dataset, then build one dataset
// and a cross-session report (docs/batch.md). Each session is a chain of cached steps in
// DIR/<name>/: calibration/ (`calibrate`), frames/ (the images, extracted once), labels/
// (`label` with the calibration and its corrected trajectory). A step is redone only when
// what it was made from changed (the bag, the rig, a flag of that step, an earlier step's
// output); a killed run resumes. A failed session is recorded with its reason and the others
// go on. Sessions can be shared between machines (shard_index / shard_count) and merged.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "roughlabel/core/status.h"
#include "roughlabel/evaluation/calibration_consistency.h"
#include "roughlabel/io/session_list.h"
#include "roughlabel/pipeline/build_dataset.h"
#include "roughlabel/pipeline/calibrate_session.h"
#include "roughlabel/pipeline/label_session.h"

namespace roughlabel::pipeline {

struct BatchOptions {
  std::vector<io::SessionEntry> sessions;  // any order; run and reported sorted by name
  std::string sessions_source;             // the sessions file or the --bags pattern (reports)
  std::string out_dir;
  // Sessions run at once on this machine, and the label threads of the whole batch
  // (0 = every core), divided between them. Calibration always runs on one thread per
  // session: Ceres' multi-threaded solve is not bit-reproducible (docs/decisions.md).
  int jobs = 1;
  int threads = 0;
  // This machine's share: the sessions whose position in name order is shard_index modulo
  // shard_count (0-based). A shard builds no dataset and no report; `merge` does.
  int shard_index = 0;
  int shard_count = 1;
  // Only build the dataset and the report from the sessions' recorded results.
  bool merge = false;
  // Calibrate every session (a session's own `calibrate: false` turns it off for it).
  bool calibrate = true;
  // A failed step whose inputs have not changed is not run again unless this is set.
  bool retry_failed = false;
  // Templates: the batch fills in each session's bag, rig, output paths, calibration,
  // trajectory, frames folder and threads. `label.flags` and `calibrate_flags` are what the
  // cached steps are compared on (with the inputs' checksums).
  LabelOptions label;
  CalibrateSessionOptions calibration;
  std::map<std::string, std::string> calibrate_flags;
  DatasetOptions dataset;  // labels_dirs and out_dir are the batch's
  std::map<std::string, std::string> dataset_flags;
  bool build_dataset = true;
  evaluation::ConsistencyOptions consistency;
  bool progress = true;  // a line per finished step and the ETA on stderr
  // Shared caches (`roughlabel ablate`: many batches over the same sessions). When set, a
  // session's calibration lives in <calibration_cache_dir>/<name>/<identity checksum>/, so
  // batches whose calibration flags agree share one, and its frames in
  // <frames_cache_dir>/<name>/. Empty: both in the session's own folder.
  std::string calibration_cache_dir;
  std::string frames_cache_dir;

  // The counts, the shard, the templates' own checks (label, calibration, dataset).
  Status Check() const;
};

// What a session's steps did in this run (shown, not recorded: a resumed run and an
// uninterrupted one must write the same files).
enum class StepRun { kOff, kRan, kCached, kFailed };

struct BatchSessionResult {
  std::string name;
  std::string status;  // "ok" | "failed" | "skipped"
  std::string reason;  // one line when failed or skipped
  std::string bag_path;
  std::string bag_sha;  // the bag's size and sampled fingerprint (io/fingerprint.h)
  bool calibrated = false;
  std::string calibration_path;  // its C.yaml when calibrated (this run only, not recorded)
  // time_offset_s, the rotation and translation parameters with sigmas, the verdicts, the
  // reprojection RMS: from calibration/calibration_report.json (null when not calibrated).
  std::string calibration_json = "null";
  int frames = 0;
  int labeled_frames = 0;
  // The calibration and label steps' wall times, as recorded when they ran (the one-off
  // frame extraction is not included: a rerun reads the same number).
  double seconds = 0.0;
  // Merge: the session has no result made from the current inputs and flags (`reason` says
  // which step); it is reported missing, not failed.
  bool stale = false;
  StepRun calibration_step = StepRun::kOff, frames_step = StepRun::kOff, label_step = StepRun::kOff;
};

struct BatchSummary {
  std::vector<BatchSessionResult> sessions;  // this run's (a shard's share), by name
  // Merge: listed sessions without a result made from the current inputs and flags, as
  // "name (why)".
  std::vector<std::string> missing;
  int ok = 0, failed = 0, skipped = 0;
  bool built_dataset = false;
  std::string dataset_error;  // why the dataset could not be built (the report is written)
  bool dataset_cached = false;
  DatasetSummary dataset;
  std::vector<std::string> flagged;  // sessions the consistency check flags, with the reason
  std::string report_json_path, report_md_path;
  double seconds = 0.0;
  // Any failed or missing session: the command exits 1.
  bool AllOk() const { return failed == 0 && missing.empty(); }
};

// The sessions of shard `index` of `count` (by name order), sorted by name.
std::vector<io::SessionEntry> ShardSessions(std::vector<io::SessionEntry> sessions, int index,
                                            int count);

// Runs the batch. Errors are for the batch as a whole (bad options, an unwritable out_dir, a
// failing dataset build); a session's failure is in its result.
StatusOr<BatchSummary> RunBatch(const BatchOptions& options);

// The summary table for people (one row per session, then the totals).
std::string FormatBatchSummary(const BatchSummary& summary);

}  // namespace roughlabel::pipeline
