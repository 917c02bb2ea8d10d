#include "roughlabel/pipeline/ablate.h"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>

#include "ablate_report.h"
#include "ablate_score.h"
#include "batch_session.h"
#include "roughlabel/core/options_check.h"
#include "roughlabel/core/stopwatch.h"
#include "roughlabel/imu/roughness_metric.h"
#include "roughlabel/io/files.h"
#include "roughlabel/io/rig_io.h"
#include "roughlabel/pipeline/batch.h"

namespace roughlabel::pipeline {
namespace {

using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

// One session of the ablation: its batch entry (the nominal rig) and, when simulated, its
// folder with the truth.
struct Session {
  io::SessionEntry entry;
  std::string sim_dir;
};

// The simulated session of `seed`, made unless DIR/sessions/seed_<n>.json records one made
// with the same seed and simulation flags (and its bag is there).
StatusOr<Session> SimulatedSession(const AblateOptions& o, int seed) {
  Session s;
  s.entry.name = "seed_" + std::to_string(seed);
  s.sim_dir = o.out_dir + "/sessions/" + s.entry.name;
  s.entry.bag_path = s.sim_dir + "/session.bag";
  s.entry.rig_path = s.sim_dir + "/rig_nominal.yaml";
  Json identity;
  identity["seed"] = seed;
  Json flags = Json::object();
  for (const auto& [k, v] : o.simulation_flags) flags[k] = v;
  identity["flags"] = flags;
  // What the simulator writes: 2 = with the footprint truth (truth/footprint, truth/range);
  // 3 = the p2p truth from noise-free depth by default (issue 20 part 0). A session simulated
  // before is made again.
  identity["truth_layout"] = 3;
  const std::string record = s.sim_dir + ".json";
  if (ReadJsonObject(record) == identity && io::FileExists(s.entry.bag_path) &&
      io::FileExists(s.sim_dir + "/truth/terrain.csv")) {
    return s;
  }
  std::remove(record.c_str());
  if (o.progress) std::cerr << "ablate: simulating seed " << seed << " ...\n";
  SimulationOptions sim = o.simulation;
  sim.out_dir = s.sim_dir;
  sim.sim.seed = static_cast<uint64_t>(seed);
  sim.overwrite = true;
  ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(o.out_dir + "/sessions"));
  const auto simulated = SimulateSession(sim);
  if (!simulated.ok())
    return simulated.status().WithContext("simulate seed " + std::to_string(seed));
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(record, identity.dump(2) + "\n"));
  return s;
}

// x_cam' = R_x(rotation_error) x_cam: the camera pitched by the error about its own x axis.
Rig InjectErrors(Rig rig, const AblationVariant& v) {
  rig.time_offset_s += v.time_offset_error_s;
  const Eigen::AngleAxisd pitch(v.rotation_error_deg * M_PI / 180.0, Eigen::Vector3d::UnitX());
  rig.cam_from_robot = Eigen::Isometry3d(pitch) * rig.cam_from_robot;
  return rig;
}

bool Injects(const AblationVariant& v) {
  return v.time_offset_error_s != 0.0 || v.rotation_error_deg != 0.0;
}

// The sessions as the variant labels them: its rig (with injected errors: a rig file of its
// own in DIR/rigs/<variant>/), trajectory and calibration.
StatusOr<std::vector<io::SessionEntry>> VariantSessions(const AblateOptions& o,
                                                        const AblationVariant& v,
                                                        const std::vector<Session>& sessions) {
  std::vector<io::SessionEntry> out;
  for (const Session& s : sessions) {
    io::SessionEntry e = s.entry;
    e.calibrate = v.calibrate;
    if (v.rig == VariantRig::kTruth) e.rig_path = s.sim_dir + "/truth/rig.yaml";
    if (v.trajectory == VariantTrajectory::kTruth) {
      e.trajectory_path = s.sim_dir + "/truth/trajectory.csv";
    }
    if (Injects(v)) {
      ROUGHLABEL_ASSIGN_OR_RETURN(const Rig rig, io::LoadRig(e.rig_path));
      const std::string dir = o.out_dir + "/rigs/" + v.name;
      ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(dir));
      e.rig_path = dir + "/" + s.entry.name + ".yaml";
      // Written only when it changed: the label step's record compares the rig's checksum.
      const std::string text = io::RigToYaml(InjectErrors(rig, v));
      const auto old = io::ReadFile(e.rig_path);
      if (!old.ok() || *old != text)
        ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(e.rig_path, text));
    }
    out.push_back(e);
  }
  return out;
}

BatchOptions BatchFor(const AblateOptions& o, const LabelOptions& label,
                      std::vector<io::SessionEntry> sessions, const std::string& out_dir) {
  BatchOptions b;
  b.sessions = std::move(sessions);
  b.sessions_source = "roughlabel ablate";
  b.out_dir = out_dir;
  b.jobs = o.jobs;
  b.threads = o.threads;
  b.label = label;
  b.label.no_images = false;
  b.label.write_overlays = false;
  b.label.write_plots = false;
  // Simulated sessions score the felt precision, which needs each pixel's path time.
  b.label.write_label_time = !o.simulate_seeds.empty();
  b.calibrate = false;
  b.build_dataset = false;
  b.progress = false;
  b.calibration_cache_dir = o.out_dir + "/cache/calibration";
  b.frames_cache_dir = o.out_dir + "/cache/frames";
  return b;
}

// The truth reference's labeling: the variant's IMU labeling, from the true rig and trajectory
// with the true time alignment (stamp sync with the rig's offset).
LabelOptions ReferenceLabeling(const LabelOptions& variant) {
  LabelOptions r = variant;
  // The reference scores the IMU labels only: no p2p labels (the costly part) for it.
  r.p2p = false;
  for (const char* flag :
       {"p2p", "p2p_radius_m", "p2p_mode", "p2p_include_query", "p2p_neighbors"}) {
    r.flags.erase(flag);
  }
  r.sync = LabelOptions().sync;
  r.time_offset_override_s.reset();
  for (const char* flag :
       {"sync", "sync_camera_rate_hz", "sync_imu_rate_hz", "time_offset_override_s"}) {
    r.flags.erase(flag);
  }
  return r;
}

std::string Count(int n, const char* what) { return std::to_string(n) + " " + what; }

}  // namespace

const std::vector<evaluation::AblationMetric>& AblationMetrics() {
  using evaluation::Better;
  static const std::vector<evaluation::AblationMetric> metrics = {
      {"imu_agreement_pct", Better::kHigher,
       "IMU labels equal to the reference's, % of the pixels labeled by either"},
      {"imu_terrain_eta2", Better::kHigher,
       "eta^2 of log10 IMU metric by true terrain type (1 = the metric tells the terrains apart)"},
      {"footprint_precision_pct", Better::kHigher,
       "IMU-labeled pixels that see ground within half the vehicle width of the driven path, %"},
      {"footprint_recall_pct", Better::kHigher,
       "pixels seeing driven ground in the label rows that got an IMU label, %"},
      {"felt_precision_pct", Better::kHigher,
       "IMU-labeled pixels that see the ground under the vehicle when their path point was "
       "driven, %"},
      {"p2p_mean_iou_pct", Better::kHigher,
       "p2p labels vs the true p2p classes inside the labels: mean IoU, %"},
      {"p2p_class_avg_acc_pct", Better::kHigher,
       "p2p labels vs the true p2p classes inside the labels: class-average accuracy, %"},
      {"p2p_coverage_pct", Better::kHigher, "IMU-labeled pixels that got a p2p class, %"},
      {"rotation_error_deg", Better::kLower, "camera rotation of the rig used vs the truth, deg"},
      {"translation_error_cm", Better::kLower, "camera position of the rig used vs the truth, cm"},
      {"time_offset_error_ms", Better::kLower, "|time offset used - true offset|, ms"},
      {"labeled_frames_pct", Better::kNeither, "frames that got labels, %"},
  };
  return metrics;
}

Status AblateOptions::Check() const {
  if (out_dir.empty()) return Status::Error("`out_dir` is required");
  if (variants.empty()) return Status::Error("no variants: give at least one flagfile");
  if (sessions.empty() && simulate_seeds.empty()) {
    return Status::Error("no sessions: give a sessions list or simulate seeds");
  }
  ROUGHLABEL_CHECK_FIELD(InRange(jobs, 1, kMaxThreads), "jobs",
                         "in 1.." + std::to_string(kMaxThreads), jobs);
  ROUGHLABEL_CHECK_FIELD(InRange(threads, 0, kMaxThreads), "threads",
                         "in 0.." + std::to_string(kMaxThreads), threads);
  std::set<std::string> names;
  for (const AblationVariant& v : variants) {
    if (const Status ok = io::CheckSessionName(v.name); !ok.ok()) {
      return Status::Error("variant `" + v.name + "` (" + v.source + "): its name " + ok.message());
    }
    if (!names.insert(v.name).second) {
      return Status::Error("two variants are named `" + v.name + "` (" + v.source +
                           "): rename one flagfile");
    }
    const bool truth = v.rig == VariantRig::kTruth || v.trajectory == VariantTrajectory::kTruth;
    if (truth && !sessions.empty()) {
      return Status::Error("variant `" + v.name + "` uses the truth, which recorded sessions " +
                           "do not have: ablate it on simulated sessions only");
    }
    if (v.calibrate && (Injects(v) || truth)) {
      return Status::Error("variant `" + v.name + "` calibrates and injects errors or uses the " +
                           "truth: give --calibrate=false with those");
    }
    if (!std::isfinite(v.time_offset_error_s) || std::fabs(v.time_offset_error_s) > 10.0 ||
        !std::isfinite(v.rotation_error_deg) || std::fabs(v.rotation_error_deg) > 90.0) {
      return Status::Error("variant `" + v.name + "`: injected errors must be within 10 s and " +
                           "90 deg");
    }
    // The templates' paths are the batch's to fill in: checked with stand-ins.
    LabelOptions l = v.label;
    l.bag_path = l.rig_path = l.out_dir = "(per session)";
    ROUGHLABEL_RETURN_IF_ERROR(l.Check().WithContext("variant `" + v.name + "`"));
    if (v.calibrate) {
      CalibrateSessionOptions c = v.calibration;
      c.bag_path = c.rig_path = c.out_path = "(per session)";
      ROUGHLABEL_RETURN_IF_ERROR(c.Check().WithContext("variant `" + v.name + "`"));
    }
  }
  if (reference != "truth" && names.count(reference) == 0) {
    return Status::Error("`reference` '" + reference + "' is neither `truth` nor a variant's " +
                         "name");
  }
  if (reference == "truth" && !sessions.empty()) {
    return Status::Error("`reference` truth needs simulated sessions only: recorded sessions " +
                         std::string("have no truth (give --reference VARIANT)"));
  }
  if (!sweep_x.empty()) {
    bool known = false;
    for (const auto& m : AblationMetrics()) known = known || m.name == sweep_x;
    if (!known) return Status::Error("`sweep_x` '" + sweep_x + "' is not a metric");
  }
  for (int seed : simulate_seeds) {
    ROUGHLABEL_CHECK_FIELD(seed >= 0, "simulate_seeds", ">= 0", seed);
  }
  return Status::Ok();
}

StatusOr<AblationSummary> RunAblation(const AblateOptions& o) {
  ROUGHLABEL_RETURN_IF_ERROR(o.Check());
  const auto t0 = Clock::now();
  ROUGHLABEL_RETURN_IF_ERROR(io::CheckWritableDirectory(o.out_dir, "`out_dir`"));
  ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(o.out_dir));
  std::vector<Session> sessions;
  for (const io::SessionEntry& e : o.sessions) sessions.push_back({e, ""});
  for (int seed : o.simulate_seeds) {
    ROUGHLABEL_ASSIGN_OR_RETURN(Session s, SimulatedSession(o, seed));
    sessions.push_back(std::move(s));
  }
  AblationSummary summary;
  for (const Session& s : sessions) summary.sessions.push_back(s.entry.name);

  // Variant runs first (a reference variant's labels are needed by every other variant).
  std::map<std::string, BatchSummary> runs;
  std::map<std::string, std::vector<io::SessionEntry>> variant_sessions;
  for (size_t i = 0; i < o.variants.size(); ++i) {
    const AblationVariant& v = o.variants[i];
    const auto tv = Clock::now();
    ROUGHLABEL_ASSIGN_OR_RETURN(std::vector<io::SessionEntry> entries,
                                VariantSessions(o, v, sessions));
    variant_sessions[v.name] = entries;
    BatchOptions b = BatchFor(o, v.label, std::move(entries), o.out_dir + "/runs/" + v.name);
    b.calibrate = v.calibrate;
    b.calibration = v.calibration;
    b.calibrate_flags = v.calibrate_flags;
    auto batch = RunBatch(b);
    if (!batch.ok()) return batch.status().WithContext("variant `" + v.name + "`");
    BatchSummary run = std::move(*batch);
    int ran = 0;
    for (const auto& r : run.sessions) {
      ran += r.label_step == StepRun::kRan || r.calibration_step == StepRun::kRan ? 1 : 0;
      if (r.status != "ok") summary.failures.push_back(v.name + " / " + r.name + ": " + r.reason);
    }
    if (o.progress) {
      char line[256];
      std::snprintf(line, sizeof(line), "ablate: variant %zu/%zu %s: %d ok of %zu (%s) in %.1f s\n",
                    i + 1, o.variants.size(), v.name.c_str(), run.ok, run.sessions.size(),
                    ran > 0 ? Count(ran, "ran").c_str() : "cached", SecondsSince(tv));
      std::cerr << line;
    }
    runs[v.name] = std::move(run);
  }

  // Truth references (simulated sessions): one batch per distinct reference labeling.
  std::map<std::string, std::string> reference_dirs;  // variant -> reference batch folder
  if (o.reference == "truth") {
    std::vector<io::SessionEntry> truth_sessions;
    for (const Session& s : sessions) {
      io::SessionEntry e = s.entry;
      e.rig_path = s.sim_dir + "/truth/rig.yaml";
      e.trajectory_path = s.sim_dir + "/truth/trajectory.csv";
      e.calibrate = false;
      truth_sessions.push_back(e);
    }
    std::set<std::string> done;
    for (const AblationVariant& v : o.variants) {
      const LabelOptions ref = ReferenceLabeling(v.label);
      Json flags = Json::object();
      for (const auto& [k, value] : ref.flags) flags[k] = value;
      const std::string dir = o.out_dir + "/reference/" + io::TextChecksum(flags.dump());
      reference_dirs[v.name] = dir;
      if (!done.insert(dir).second) continue;
      const auto tr = Clock::now();
      const auto batch = RunBatch(BatchFor(o, ref, truth_sessions, dir));
      if (!batch.ok()) return batch.status().WithContext("truth reference");
      const BatchSummary& run = *batch;
      for (const auto& r : run.sessions) {
        if (r.status != "ok") {
          return Status::Error("the truth reference labels of " + r.name + " (for variant `" +
                               v.name + "`) failed: " + r.reason);
        }
      }
      if (o.progress) {
        std::fprintf(stderr, "ablate: truth reference for %s in %.1f s\n", v.name.c_str(),
                     SecondsSince(tr));
      }
    }
  } else {
    for (const AblationVariant& v : o.variants) {
      if (v.name != o.reference) reference_dirs[v.name] = o.out_dir + "/runs/" + o.reference;
    }
  }

  // Scores.
  for (const AblationVariant& v : o.variants) {
    const BatchSummary& run = runs.at(v.name);
    for (size_t k = 0; k < sessions.size(); ++k) {
      const Session& s = sessions[k];
      const BatchSessionResult* r = nullptr;
      for (const auto& candidate : run.sessions) {
        if (candidate.name == s.entry.name) r = &candidate;
      }
      if (r == nullptr || r->status != "ok") continue;
      ScoreInputs in;
      in.session = s.entry.name;
      in.variant = v.name;
      in.labels_dir = SessionDirs(o.out_dir + "/runs/" + v.name, s.entry.name).labels;
      const auto ref = reference_dirs.find(v.name);
      if (ref != reference_dirs.end()) {
        in.reference_dir = SessionDirs(ref->second, s.entry.name).labels;
      }
      in.sim_dir = s.sim_dir;
      in.p2p = v.label.p2p;
      in.categorical = v.label.classes != imu::ImuClasses::kContinuous;
      in.no_information = static_cast<int>(imu::NoInformationValue(v.label.classes));
      in.frames = r->frames;
      in.labeled_frames = r->labeled_frames;
      Rig used;
      if (!s.sim_dir.empty()) {
        const std::string rig_path =
            r->calibrated ? r->calibration_path : variant_sessions.at(v.name)[k].rig_path;
        ROUGHLABEL_ASSIGN_OR_RETURN(used, io::LoadRig(rig_path));
        in.used_rig = &used;
      }
      const auto values = ScoreSessionVariant(in);
      if (!values.ok()) return values.status().WithContext(v.name + " / " + s.entry.name);
      summary.values.insert(summary.values.end(), values->begin(), values->end());
    }
  }
  std::vector<std::string> variant_names;
  for (const auto& v : o.variants) variant_names.push_back(v.name);
  summary.table = evaluation::SummarizeAblation(summary.values, variant_names, AblationMetrics());
  ROUGHLABEL_RETURN_IF_ERROR(WriteAblationResults(o, &summary));
  summary.seconds = SecondsSince(t0);
  return summary;
}

}  // namespace roughlabel::pipeline
