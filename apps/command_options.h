// Options structs built from the flags of `label`, `calibrate` and `dataset`: each command
// runs on its own, and `batch` applies the same flags to every session. Errors carry the flag
// names already.
#pragma once

#include <map>
#include <string>

#include "option_flags.h"
#include "roughlabel/core/status.h"
#include "roughlabel/pipeline/build_dataset.h"
#include "roughlabel/pipeline/calibrate_session.h"
#include "roughlabel/pipeline/label_session.h"
#include "roughlabel/pipeline/simulate_session.h"

namespace roughlabel::apps {

// label_command.cc: every label flag and the shared ones (--bag, --rig, --out, --topic_*,
// --threads, --overwrite); `flags` and `command_line` filled for the manifest.
StatusOr<pipeline::LabelOptions> LabelOptionsFromFlags();
const FieldFlags& LabelFieldFlags();

// calibrate_command.cc.
StatusOr<pipeline::CalibrateSessionOptions> CalibrateOptionsFromFlags();
const FieldFlags& CalibrateFieldFlags();
// Every flag that can change a calibrated number (the calib_* flags but the diagnostics and
// output paths, the --topic_* flags), name -> value: what a cached calibration must match.
std::map<std::string, std::string> CalibrateIdentityFlags();

// dataset_command.cc (labels_dirs from --labels).
StatusOr<pipeline::DatasetOptions> DatasetOptionsFromFlags();
const FieldFlags& DatasetFieldFlags();
// Every flag that can change a dataset byte, name -> value.
std::map<std::string, std::string> DatasetIdentityFlags();

// `simulate`'s flags (simulate_command.cc) as SimulationOptions; the ones given, with the
// version (what a simulated session is made from: the others are the version's defaults).
StatusOr<pipeline::SimulationOptions> SimulationOptionsFromFlags();
std::map<std::string, std::string> SimulationIdentityFlags();

}  // namespace roughlabel::apps
