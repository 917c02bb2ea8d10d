// One session of `roughlabel batch`: its cached steps (calibration, labels) in DIR/<name>/ and
// its recorded result (session.json). Internal to the batch pipeline.
//
//   DIR/<name>/calibration/       C.yaml, trajectory.csv, calibration_report.{txt,json}
//   DIR/<name>/frames/            the images, extracted once (label --frames)
//   DIR/<name>/labels/            the `label` output layout (SPEC §10)
//   DIR/<name>/calibration_step.json, label_step.json   what each step was made from
//   DIR/<name>/session.json       the session's row of batch_report.json
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "roughlabel/core/status.h"
#include "roughlabel/io/session_list.h"
#include "roughlabel/pipeline/batch.h"

namespace roughlabel::pipeline {

inline constexpr char kBatchTool[] = "roughlabel batch";
inline constexpr char kSessionJson[] = "session.json";
inline constexpr char kCalibrationStepJson[] = "calibration_step.json";
inline constexpr char kLabelStepJson[] = "label_step.json";

// Paths of one session's folder.
struct SessionDirs {
  SessionDirs(const std::string& out_dir, const std::string& name);
  // The calibration step's files (C.yaml, trajectory, reports, its record) in `folder`.
  void UseCalibrationFolder(const std::string& folder);
  std::string root, calibration, frames, labels;
  std::string calibration_yaml, trajectory_csv, calibration_report_json;
  std::string calibration_step, label_step, session_json;
};

// Runs (or reuses) the session's steps and writes its session.json. Never fails the batch:
// any error becomes status "failed" with the one-line reason. `label_threads` is this
// session's share of the batch's threads.
// `step_done` is called with a line for people when the calibration step has finished (the
// label step's line is the session's).
BatchSessionResult RunBatchSession(const BatchOptions& options, const io::SessionEntry& session,
                                   int label_threads,
                                   const std::function<void(const std::string&)>& step_done);

// The file's JSON object, or null when it is missing or not a JSON object (a record the batch
// did not write is no record).
nlohmann::ordered_json ReadJsonObject(const std::string& path);

// "off", "ran", "cached", "failed".
const char* StepRunName(StepRun run);

// session.json's text for a result. The run-only fields (the steps' StepRun, stale) are not
// recorded. Merge rebuilds a result from the step records the same way a run does.
std::string SessionResultJson(const BatchSessionResult& result);

}  // namespace roughlabel::pipeline
