// The --out folder of `roughlabel label` before anything is written to it: the run's identity
// (what the outputs are made from), the decision to start, resume or replace, and the
// refusal when the folder holds another run's outputs or files the tool did not write
// (docs/decisions.md, "Reliability: output folders"). Internal to the label pipeline.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "roughlabel/core/status.h"
#include "roughlabel/pipeline/label_session.h"

namespace roughlabel::pipeline {

// manifest.json's "run_identity": the bag (path, size, sampled fingerprint; io/fingerprint.h),
// the content checksums of the rig, calibration and trajectory files, every setting that
// changes an output byte and every flag but --threads, --progress and --overwrite.
StatusOr<nlohmann::ordered_json> LabelRunIdentity(const LabelOptions& options);

enum class OutFolderAction {
  kStart,      // new or empty folder
  kResume,     // same identity: finished frames are skipped
  kOverwrite,  // --overwrite: the earlier outputs go first (only the tool's files)
};

struct OutFolderPlan {
  OutFolderAction action = OutFolderAction::kStart;
  nlohmann::ordered_json identity;
};

// Reads DIR/manifest.json (if any) and decides; writes nothing. Refuses: a folder with files
// but no roughlabel label manifest (unless they are all the tool's own and --overwrite), an
// earlier run of another identity (the reason names what differs) unless --overwrite.
StatusOr<OutFolderPlan> PlanOutFolder(const LabelOptions& options);

// Carries the plan out: removes the earlier outputs (kOverwrite) or a killed run's temporary
// files (kResume), creates the folder and writes the identity into an incomplete
// manifest.json, so that a run killed from here on can be resumed and is never mistaken for
// another.
Status PrepareOutFolder(const LabelOptions& options, const OutFolderPlan& plan);

// The manifest written by PrepareOutFolder: tool, version, "complete": false, identity.
std::string IncompleteManifestJson(const nlohmann::ordered_json& identity);

}  // namespace roughlabel::pipeline
