// The sessions of a `roughlabel batch` run: a sessions.yaml list, or a glob of bag files.
//
//   rig: rigs/husky.yaml                  # default rig (optional when every session has one)
//   sessions:
//     - {name: run_001, bag: bags/run_001.bag}
//     - {name: run_002, bag: bags/run_002.bag, rig: rigs/husky_after_remount.yaml}
//     - {name: run_003, bag: /data/run_003.bag, calibrate: false}
//     - {name: sim_001, bag: sim/session.bag, trajectory: sim/truth/trajectory.csv, calibrate: false}
//     - {name: run_004, bag: bags/run_004.bag, skip: "IMU cable loose"}   # listed, not run
//
// Neither reader opens the bags or rigs: a missing bag is one failed session in the batch,
// not a refused list.
#pragma once

#include <string>
#include <vector>

#include "roughlabel/core/status.h"

namespace roughlabel::io {

struct SessionEntry {
  std::string name;      // a safe folder name (CheckSessionName), unique in the list
  std::string bag_path;  // relative paths resolved against the sessions.yaml folder
  std::string rig_path;  // the session's `rig`, else the top-level `rig`
  // `trajectory`: a t,x,y,theta CSV (label --trajectory) that an uncalibrated session's labels
  // use instead of dead reckoning (a calibrated session uses the calibration's). Optional.
  std::string trajectory_path;
  bool calibrate = true;
  std::string skip_reason;  // non-empty: the batch reports the session as skipped, runs nothing
};

// The most characters in a session name (it becomes a folder name and part of file names).
inline constexpr int kMaxSessionNameChars = 100;

// OK when `name` can be a folder at the top of the batch output: 1..100 characters of
// [A-Za-z0-9._-], not starting with '.', and not one of the batch's own names there
// (`dataset`, anything starting with `batch_`; compared ignoring case). The error says
// why, without context: callers prefix where the name came from.
Status CheckSessionName(const std::string& name);

// Reads sessions.yaml (format above). Relative `bag` / `rig` paths are resolved against the
// file's folder, absolute ones are kept. Sorted by name. An error naming the file, the
// session (numbered from 1, and its name) and the key for: a file that is not YAML or not
// a mapping, unknown keys, a missing or empty `name` / `bag`, no `rig` for a session and no
// top-level `rig`, an unsafe name, two names equal ignoring case (they would share a folder
// on a case-insensitive disk), a `calibrate` that is not true/false, a `skip` that is not a one-line reason, no sessions.
StatusOr<std::vector<SessionEntry>> ReadSessionList(const std::string& yaml_path);
// The same on text already read; `source` names it in messages, relative paths are resolved
// against `base_dir` (empty: kept relative).
StatusOr<std::vector<SessionEntry>> ParseSessionList(const std::string& yaml_text,
                                                     const std::string& source,
                                                     const std::string& base_dir);

// `--bags 'bags/*.bag' --rig R`: one session per file glob(3) matches, named by the file
// name without its last extension, all with rig `rig_path`, calibrate = true, sorted by
// name. An error naming the pattern when nothing matches, a match is a folder, two files
// give the same name (a/x.bag, b/x.bag) or a name is not safe (CheckSessionName).
StatusOr<std::vector<SessionEntry>> SessionsFromGlob(const std::string& pattern,
                                                     const std::string& rig_path);

}  // namespace roughlabel::io
