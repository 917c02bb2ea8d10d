// roughlabel ablate --simulate_seeds 1,2,3 | --sessions F  --variants A.flags,B.flags | DIR
//                   [--reference truth|VARIANT] --out DIR [--jobs N]:
// each variant (a flagfile of label, calibrate and the variant flags below) over every session,
// scored and tabled (docs/ablate.md). Thin: flags -> pipeline::AblateOptions ->
// pipeline::RunAblation. The command line's own label and calibrate flags are every variant's
// base; a variant's flagfile is applied on top of them, then undone for the next.
#include <gflags/gflags.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "command_options.h"
#include "commands.h"
#include "flags.h"
#include "option_flags.h"
#include "roughlabel/io/files.h"
#include "roughlabel/io/session_list.h"
#include "roughlabel/pipeline/ablate.h"

DEFINE_string(simulate_seeds, "",
              "ablate: simulated sessions, comma-separated seeds (1,2,3), in DIR/sessions/.");
DEFINE_string(simulate_flagfile, "",
              "ablate: simulate flags for the simulated sessions (a flagfile; default: "
              "`simulate`'s defaults).");
DEFINE_string(variants, "",
              "ablate: comma-separated flagfiles, or a folder (every *.flags in it, by name); a "
              "variant is named by its file name without .flags.");
DEFINE_string(reference, "truth",
              "ablate: truth (simulated sessions: each variant's labeling from the true rig, "
              "trajectory and offset) or a variant's name (its labels are the reference).");
DEFINE_string(sweep_x, "",
              "ablate: a metric (e.g. time_offset_error_ms) to plot every other metric against "
              "(plots/sweep_<metric>.png).");
DEFINE_string(results_dir, "",
              "ablate: where results.csv, results.md and plots/ go (default --out): "
              "experiments over the same sessions share --out's runs and caches.");
DEFINE_string(variant_rig, "nominal",
              "ablate variant: the rig the labels start from: nominal (the session's) | truth "
              "(simulated sessions).");
DEFINE_string(variant_trajectory, "dead_reckoning",
              "ablate variant: dead_reckoning | truth (the simulator's trajectory).");
DEFINE_double(inject_time_offset_error_ms, 0.0,
              "ablate variant: added to the rig's time offset (ms; needs --calibrate=false). "
              "Giving it (or --inject_rotation_error_deg) makes the variant a sweep point.");
DEFINE_double(inject_rotation_error_deg, 0.0,
              "ablate variant: the camera pitched by this much about its x axis (deg; needs "
              "--calibrate=false).");

DECLARE_string(sessions);
DECLARE_int32(jobs);
DECLARE_bool(calibrate);
DECLARE_bool(progress);
DECLARE_string(flagfile);

namespace roughlabel::apps {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> SplitComma(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

StatusOr<std::vector<int>> ParseSeeds(const std::string& text) {
  std::vector<int> seeds;
  for (const std::string& s : SplitComma(text)) {
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (*end != '\0' || v < 0 || v > 2147483647L) {
      return Status::Error("--simulate_seeds: '" + s + "' is not a seed (an integer >= 0)");
    }
    if (std::find(seeds.begin(), seeds.end(), static_cast<int>(v)) != seeds.end()) {
      return Status::Error("--simulate_seeds: seed " + s + " is given twice");
    }
    seeds.push_back(static_cast<int>(v));
  }
  if (seeds.empty()) return Status::Error("--simulate_seeds '" + text + "' names no seed");
  return seeds;
}

// The flagfiles of --variants: a folder's *.flags by name, or the list as given.
StatusOr<std::vector<std::string>> VariantFiles(const std::string& spec) {
  std::error_code ec;
  if (fs::is_directory(spec, ec)) {
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(spec, ec)) {
      if (e.path().extension() == ".flags") files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) return Status::Error("--variants " + spec + " holds no *.flags file");
    return files;
  }
  std::vector<std::string> files = SplitComma(spec);
  if (files.empty()) return Status::Error("--variants names no flagfile");
  for (const std::string& f : files) {
    if (!io::FileExists(f)) return Status::Error("--variants: " + f + " does not exist");
  }
  return files;
}

// Every `--name` in the flagfile (and what it includes) is a flag of this binary: gflags'
// own message would be swallowed with the libraries' stderr, so name the flag here.
Status CheckFlagfile(const std::string& path, int depth = 0) {
  if (depth > 10) return Status::Error(path + ": flagfiles include each other too deeply");
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::string text, io::ReadFile(path));
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos || line[start] == '#') continue;
    if (line.compare(start, 1, "-") != 0) {
      return Status::Error(path + ":" + std::to_string(number) + ": '" + line +
                           "' is not a flag (--name=value)");
    }
    std::string name = line.substr(line.find_first_not_of('-', start));
    const std::string value =
        name.find('=') == std::string::npos ? "" : name.substr(name.find('=') + 1);
    name = name.substr(0, name.find_first_of("= \t"));
    if (name == "flagfile") {
      ROUGHLABEL_RETURN_IF_ERROR(CheckFlagfile(value, depth + 1));
      continue;
    }
    gflags::CommandLineFlagInfo info;
    const bool known =
        gflags::GetCommandLineFlagInfo(name.c_str(), &info) ||
        (name.rfind("no", 0) == 0 && gflags::GetCommandLineFlagInfo(name.substr(2).c_str(), &info));
    if (!known) {
      return Status::Error(path + ":" + std::to_string(number) + ": unknown flag --" + name);
    }
  }
  return Status::Ok();
}

Status ApplyFlagfile(const std::string& path) {
  ROUGHLABEL_RETURN_IF_ERROR(CheckFlagfile(path));
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::string text, io::ReadFile(path));
  if (!gflags::ReadFlagsFromString(text, "roughlabel ablate", /*errors_are_fatal=*/false)) {
    return Status::Error(path +
                         ": a flag has a bad value (run with --verbose for gflags' "
                         "message)");
  }
  return Status::Ok();
}

// One variant: the flagfile applied over the command line's flags (undone by the caller).
StatusOr<pipeline::AblationVariant> VariantFromFlags(const std::string& path) {
  pipeline::AblationVariant v;
  v.source = path;
  v.name = fs::path(path).stem().string();
  ROUGHLABEL_RETURN_IF_ERROR(ApplyFlagfile(path));
  auto label = LabelOptionsFromFlags();
  if (!label.ok()) return label.status();
  v.label = *label;
  for (const char* spread : {"threads", "progress"}) v.label.flags.erase(spread);
  v.label.command_line = "roughlabel ablate (variant " + v.name + ")";
  v.calibrate = FLAGS_calibrate;
  if (v.calibrate) {
    auto calibration = CalibrateOptionsFromFlags();
    if (!calibration.ok()) return calibration.status();
    v.calibration = *calibration;
    v.calibrate_flags = CalibrateIdentityFlags();
  }
  if (FLAGS_variant_rig == "truth") {
    v.rig = pipeline::VariantRig::kTruth;
  } else if (FLAGS_variant_rig != "nominal") {
    return Status::Error("--variant_rig '" + FLAGS_variant_rig + "' is not nominal or truth");
  }
  if (FLAGS_variant_trajectory == "truth") {
    v.trajectory = pipeline::VariantTrajectory::kTruth;
  } else if (FLAGS_variant_trajectory != "dead_reckoning") {
    return Status::Error("--variant_trajectory '" + FLAGS_variant_trajectory +
                         "' is not dead_reckoning or truth");
  }
  if (!std::isfinite(FLAGS_inject_time_offset_error_ms) ||
      std::fabs(FLAGS_inject_time_offset_error_ms) > 10000.0) {
    return Status::Error("--inject_time_offset_error_ms must be within +-10000 ms (got " +
                         std::to_string(FLAGS_inject_time_offset_error_ms) + ")");
  }
  if (!std::isfinite(FLAGS_inject_rotation_error_deg) ||
      std::fabs(FLAGS_inject_rotation_error_deg) > 90.0) {
    return Status::Error("--inject_rotation_error_deg must be within +-90 deg (got " +
                         std::to_string(FLAGS_inject_rotation_error_deg) + ")");
  }
  v.time_offset_error_s = FLAGS_inject_time_offset_error_ms / 1000.0;
  v.rotation_error_deg = FLAGS_inject_rotation_error_deg;
  v.sweep_member =
      FlagGiven("inject_time_offset_error_ms") || FlagGiven("inject_rotation_error_deg");
  return v;
}

StatusOr<pipeline::AblateOptions> AblateOptionsFromFlags() {
  pipeline::AblateOptions o;
  if (FLAGS_sessions.empty() && FLAGS_simulate_seeds.empty()) {
    return Status::Error("give --simulate_seeds 1,2,3 or --sessions sessions.yaml (or both)");
  }
  if (!FLAGS_sessions.empty()) {
    ROUGHLABEL_ASSIGN_OR_RETURN(o.sessions, io::ReadSessionList(FLAGS_sessions));
  }
  if (!FLAGS_simulate_seeds.empty()) {
    ROUGHLABEL_ASSIGN_OR_RETURN(o.simulate_seeds, ParseSeeds(FLAGS_simulate_seeds));
    gflags::FlagSaver saver;
    if (!FLAGS_simulate_flagfile.empty()) {
      ROUGHLABEL_RETURN_IF_ERROR(ApplyFlagfile(FLAGS_simulate_flagfile));
    }
    ROUGHLABEL_ASSIGN_OR_RETURN(o.simulation, SimulationOptionsFromFlags());
    o.simulation_flags = SimulationIdentityFlags();
    o.simulation_flags.erase("threads");  // how fast, not what
  }
  if (FLAGS_out.empty()) return Status::Error("--out DIR is required (the ablation's folder)");
  if (FLAGS_variants.empty()) {
    return Status::Error("--variants A.flags,B.flags or --variants DIR is required");
  }
  o.out_dir = FLAGS_out;
  o.jobs = FLAGS_jobs;
  o.threads = FlagGiven("threads") ? FLAGS_threads : 0;
  o.results_dir = FLAGS_results_dir;
  o.reference = FLAGS_reference;
  o.sweep_x = FLAGS_sweep_x;
  o.progress = FLAGS_progress;
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::vector<std::string> files, VariantFiles(FLAGS_variants));
  for (const std::string& file : files) {
    gflags::FlagSaver saver;  // the next variant starts from the command line again
    auto v = VariantFromFlags(file);
    if (!v.ok()) return v.status().WithContext("variant " + file);
    o.variants.push_back(std::move(*v));
  }
  return o;
}

}  // namespace

int RunAblate(const Args& args) {
  const std::string cmd = "ablate";
  if (!args.empty()) {
    return Fail(cmd, "unexpected argument '" + args[0] + "' (use --variants F --out DIR)");
  }
  auto options = AblateOptionsFromFlags();
  if (!options.ok()) return Fail(cmd, options.status().message());
  options->command_line = "roughlabel ablate";
  for (const char* flag : {"simulate_seeds", "simulate_flagfile", "sessions", "variants",
                           "reference", "sweep_x", "out", "results_dir"}) {
    if (FlagGiven(flag)) {
      std::string value;
      gflags::GetCommandLineOption(flag, &value);
      options->command_line += std::string(" --") + flag + " " + value;
    }
  }
  auto summary = pipeline::RunAblation(*options);
  if (!summary.ok()) return Fail(cmd, summary.status().message());
  std::cout << "ablate: " << options->variants.size() << " variants x " << summary->sessions.size()
            << " sessions, " << summary->values.size() << " values in " << summary->results_csv
            << "\n  table: " << summary->results_md << "\n  plots: " << summary->plots_dir << "\n";
  char took[64];
  std::snprintf(took, sizeof(took), "  %.1f s\n", summary->seconds);
  std::cout << took;
  if (!summary->failures.empty()) {
    return Fail(cmd, std::to_string(summary->failures.size()) +
                         " (session, variant) runs failed; first: " + summary->failures.front());
  }
  return 0;
}

}  // namespace roughlabel::apps
