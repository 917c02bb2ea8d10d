#include "batch_session.h"

#include <Eigen/Geometry>
#include <chrono>
#include <cstdio>

#include "label_out_folder.h"
#include "roughlabel/core/stopwatch.h"
#include "roughlabel/io/files.h"
#include "roughlabel/io/fingerprint.h"
#include "roughlabel/io/label_layout.h"
#include "roughlabel/io/output_dir.h"
#include "roughlabel/io/rig_io.h"
#include "roughlabel/io/session_inputs.h"
#include "roughlabel/pipeline/extract_frames.h"

namespace roughlabel::pipeline {
namespace {

using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

Status WriteJson(const std::string& path, const Json& j) {
  return io::WriteFileAtomic(path, j.dump(2) + "\n");
}

// A step's record: what it was made from, how it ended, how long it took.
struct StepRecord {
  bool matches = false;  // recorded with this identity
  bool ok = false;
  std::string reason;
  double seconds = 0.0;
  Json extra;
};

StepRecord ReadStepRecord(const std::string& path, const Json& identity) {
  StepRecord r;
  const Json j = ReadJsonObject(path);
  if (j.is_null() || j.value("tool", Json()) != kBatchTool) return r;
  r.matches = j.value("identity", Json()) == identity;
  r.ok = j.value("status", Json()) == "ok";
  r.reason = j.value("reason", Json("")).is_string() ? j.value("reason", std::string()) : "";
  const Json secs = j.value("seconds", Json(0.0));
  r.seconds = secs.is_number() ? secs.get<double>() : 0.0;
  r.extra = j.value("result", Json::object());
  return r;
}

Status WriteStepRecord(const std::string& path, const char* step, const Json& identity,
                       const Status& status, double seconds, const Json& extra) {
  Json j;
  j["tool"] = kBatchTool;
  j["step"] = step;
  j["identity"] = identity;
  j["status"] = status.ok() ? "ok" : "failed";
  j["reason"] = status.ok() ? "" : status.message();
  j["seconds"] = seconds;
  j["result"] = extra;
  return WriteJson(path, j);
}

std::string Checksum(const std::string& path) {
  const auto sum = io::FileChecksum(path);
  return sum.ok() ? *sum : "unreadable";
}

// What a calibration is made from: the bag's bytes (sampled), the rig's, every flag that can
// change a calibrated number. Paths are not part of it: a moved bag needs no new calibration.
Json CalibrationIdentity(const BatchOptions& o, const io::SessionEntry& s,
                         const io::FileFingerprint& bag) {
  Json id;
  id["bag"] = {{"size_bytes", bag.size_bytes}, {"fingerprint", bag.sampled_fnv1a64}};
  id["rig_fnv1a64"] = Checksum(s.rig_path);
  Json flags = Json::object();
  for (const auto& [k, v] : o.calibrate_flags) flags[k] = v;
  id["flags"] = flags;
  return id;
}

// The camera's orientation in the robot frame as a rotation vector (rad, robot axes) from a
// level, forward-looking camera (z_cam = x_robot, x_cam = -y_robot): about 0 roll and yaw and
// the downward tilt as pitch. Unlike the calibration's rotation_* parameters (the change from
// each session's rig file), it is comparable between sessions with different rig files.
Eigen::Vector3d CameraOrientation(const Eigen::Isometry3d& cam_from_robot) {
  Eigen::Matrix3d robot_from_level_camera;
  robot_from_level_camera << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::AngleAxisd a(cam_from_robot.rotation().transpose() *
                            robot_from_level_camera.transpose());
  return a.angle() * a.axis();
}

// The parts of calibration_report.json the batch report shows. With the calibration YAML,
// the rotation_* parameters (changes from the session's rig file) are replaced by the camera's
// orientation (camera_roll_rad, camera_pitch_rad, camera_yaw_rad; CameraOrientation) with
// the same sigmas: the change's sigma is about robot axes, to first order the orientation's.
Json CalibrationExcerpt(const std::string& report_path, const std::string& yaml_path) {
  const Json r = ReadJsonObject(report_path);
  if (r.is_null()) return nullptr;
  Json c;
  for (const char* key :
       {"verdict", "time_offset_s", "reprojection_rms_px", "termination", "parameters"}) {
    if (r.contains(key)) c[key] = r[key];
  }
  if (!io::FileExists(yaml_path) || !c.contains("parameters") || !c["parameters"].is_array()) {
    return c;  // a failed calibration writes no YAML: its report's numbers as they are
  }
  const auto rig = io::LoadRig(yaml_path);
  if (!rig.ok()) return c;
  const Eigen::Vector3d orientation = CameraOrientation(rig->cam_from_robot);
  const char* from[3] = {"rotation_roll_rad", "rotation_pitch_rad", "rotation_yaw_rad"};
  const char* to[3] = {"camera_roll_rad", "camera_pitch_rad", "camera_yaw_rad"};
  for (Json& p : c["parameters"]) {
    for (int i = 0; i < 3; ++i) {
      if (p.value("name", Json()) != from[i]) continue;
      p["name"] = to[i];
      p["value"] = orientation[i];
      p.erase("prior_sigma");  // a prior on the change, not on the orientation
    }
  }
  return c;
}

// The files the batch and `calibrate` write in a session folder (the frames and labels folders
// clean their own): their temporaries from a killed run are removed when the session starts.
io::OutputLayout SessionRecordsLayout() {
  io::OutputLayout calibration;
  for (const char* f : {"C.yaml", "trajectory.csv", "calibration_report.txt",
                        "calibration_report.json", "calibration_report_keyframes.csv"}) {
    calibration.File(f);
  }
  io::OutputLayout layout;
  layout.File(kSessionJson).File(kCalibrationStepJson).File(kLabelStepJson);
  return layout.Nested("calibration", calibration);
}

// Merge runs no step: a step whose record does not match the current inputs and flags makes
// the session's result stale (its shard must run again).
Status Stale(const char* step, BatchSessionResult* result) {
  result->stale = true;
  return Status::Error(std::string("its ") + step +
                       " were not made from the current bag, rig and flags");
}

// Runs or reuses the calibration; the error is the session's failure reason.
Status CalibrationStep(const BatchOptions& o, const io::SessionEntry& s, SessionDirs& d,
                       const io::FileFingerprint& bag, BatchSessionResult* result) {
  const Json identity = CalibrationIdentity(o, s, bag);
  if (!o.calibration_cache_dir.empty()) {
    d.UseCalibrationFolder(o.calibration_cache_dir + "/" + s.name + "/" +
                           io::TextChecksum(identity.dump()));
  }
  const StepRecord rec = ReadStepRecord(d.calibration_step, identity);
  if (rec.matches && rec.ok && io::FileExists(d.calibration_yaml) &&
      io::FileExists(d.trajectory_csv)) {
    result->calibration_step = StepRun::kCached;
    result->seconds += rec.seconds;
    return Status::Ok();
  }
  if (rec.matches && !rec.ok && !o.retry_failed) {
    result->calibration_step = StepRun::kFailed;
    result->seconds += rec.seconds;
    return Status::Error(rec.reason);
  }
  if (o.merge) return Stale("calibration", result);
  // A record left from other inputs must not outlive the run that replaces it.
  std::remove(d.calibration_step.c_str());
  CalibrateSessionOptions c = o.calibration;
  c.bag_path = s.bag_path;
  c.rig_path = s.rig_path;
  c.out_path = d.calibration_yaml;
  c.trajectory_out_path = d.trajectory_csv;
  c.report_out_prefix = d.calibration + "/calibration_report";
  c.debug_yaw_csv_path.clear();
  // One thread: Ceres' threaded reductions are not bit-reproducible (docs/decisions.md).
  c.solver.ceres.num_threads = 1;
  const auto t0 = Clock::now();
  Status status = io::MakeDirectories(d.calibration);
  if (status.ok()) status = CalibrateSession(c).status();
  const double seconds = SecondsSince(t0);
  result->seconds += seconds;
  result->calibration_step = status.ok() ? StepRun::kRan : StepRun::kFailed;
  if (!status.ok()) status = status.WithContext("calibrate");
  const Status written =
      WriteStepRecord(d.calibration_step, "calibration", identity, status, seconds, Json::object());
  return status.ok() ? written : status;
}

// Extracts the session's frames once (pipeline/extract_frames.h); a frames folder of another
// bag or image topic is the batch's own and is replaced.
Status FramesStep(const BatchOptions& o, const io::SessionEntry& s, const SessionDirs& d,
                  int threads, BatchSessionResult* result) {
  auto rig = io::LoadRig(s.rig_path);
  if (!rig.ok()) return rig.status().WithContext("rig");
  io::ApplyTopicOverrides(o.label.topics_override, &rig->topics);
  ExtractFramesOptions e;
  e.bag_path = s.bag_path;
  e.image_topic = rig->topics.image;
  e.camera_info_topic = rig->topics.camera_info;
  e.rig = *rig;
  e.frames_dir = d.frames;
  e.overwrite = true;
  e.threads = threads;
  auto frames = ExtractFrames(e);
  if (!frames.ok()) {
    result->frames_step = StepRun::kFailed;
    return frames.status().WithContext("frames");
  }
  result->frames_step = frames->extracted ? StepRun::kRan : StepRun::kCached;
  return Status::Ok();
}

// Runs or reuses the labels; the error is the session's failure reason.
Status LabelStep(const BatchOptions& o, const io::SessionEntry& s, const SessionDirs& d,
                 int threads, BatchSessionResult* result) {
  LabelOptions l = o.label;
  l.bag_path = s.bag_path;
  l.rig_path = s.rig_path;
  l.out_dir = d.labels;
  l.frames_dir = l.no_images ? "" : d.frames;
  l.calibration_path = result->calibrated ? d.calibration_yaml : "";
  l.trajectory_path = result->calibrated ? d.trajectory_csv : s.trajectory_path;
  // The batch decides when a folder is replaced: when its identity changed (below).
  l.overwrite = true;
  l.progress = false;
  l.threads = threads;
  auto id = LabelRunIdentity(l);
  if (!id.ok()) return id.status().WithContext("label");
  const StepRecord rec = ReadStepRecord(d.label_step, *id);
  const Json manifest = ReadJsonObject(io::LabelLayout(d.labels).Path(io::kManifestJson));
  const bool complete = manifest.is_object() && manifest.value("complete", Json(false)) == true;
  if (rec.matches && rec.ok && complete) {
    result->label_step = StepRun::kCached;
    if (!l.no_images) result->frames_step = StepRun::kCached;
    result->seconds += rec.seconds;
    result->frames = rec.extra.value("frames", 0);
    result->labeled_frames = rec.extra.value("labeled_frames", 0);
    return Status::Ok();
  }
  if (rec.matches && !rec.ok && !o.retry_failed) {
    result->label_step = StepRun::kFailed;
    result->seconds += rec.seconds;
    return Status::Error(rec.reason);
  }
  if (o.merge) return Stale("labels", result);
  std::remove(d.label_step.c_str());
  const auto t0 = Clock::now();
  // The frames are extracted (once) as part of the labels: a bag whose images cannot be read
  // fails this step, and its record says so.
  Status status = l.no_images ? Status::Ok() : FramesStep(o, s, d, threads, result);
  Json extra = Json::object();
  if (status.ok()) {
    auto summary = LabelSession(l);
    if (summary.ok()) {
      result->frames = summary->frames;
      result->labeled_frames = summary->frames_labeled;
      extra["frames"] = summary->frames;
      extra["labeled_frames"] = summary->frames_labeled;
    } else {
      status = summary.status().WithContext("label");
    }
  }
  const double seconds = SecondsSince(t0);
  result->seconds += seconds;
  result->label_step = status.ok() ? StepRun::kRan : StepRun::kFailed;
  const Status written = WriteStepRecord(d.label_step, "label", *id, status, seconds, extra);
  return status.ok() ? written : status;
}

Status RunSteps(const BatchOptions& o, const io::SessionEntry& s, SessionDirs& d, int label_threads,
                const std::function<void(const std::string&)>& step_done,
                BatchSessionResult* result) {
  ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(d.root));
  auto bag = io::FingerprintFile(s.bag_path);
  if (!bag.ok()) return bag.status().WithContext("bag " + s.bag_path);
  result->bag_sha = std::to_string(bag->size_bytes) + ":" + bag->sampled_fnv1a64;
  if (o.calibrate && s.calibrate) {
    const Status cal = CalibrationStep(o, s, d, *bag, result);
    char took[32] = "";
    if (result->calibration_step == StepRun::kRan) {
      std::snprintf(took, sizeof(took), " in %.1f s", result->seconds);
    }
    step_done(s.name + " calibration " + StepRunName(result->calibration_step) + took +
              (cal.ok() ? "" : ": " + cal.message()));
    // The report shows a failed calibration's numbers too (its report says why).
    const Json excerpt = CalibrationExcerpt(d.calibration_report_json, d.calibration_yaml);
    result->calibration_json = excerpt.dump();
    ROUGHLABEL_RETURN_IF_ERROR(cal);
    result->calibrated = true;
    result->calibration_path = d.calibration_yaml;
  }
  return LabelStep(o, s, d, label_threads, result);
}

}  // namespace

nlohmann::ordered_json ReadJsonObject(const std::string& path) {
  const auto text = io::ReadFile(path);
  if (!text.ok()) return nullptr;
  Json j = Json::parse(*text, nullptr, /*allow_exceptions=*/false);
  return j.is_object() ? j : Json();
}

SessionDirs::SessionDirs(const std::string& out_dir, const std::string& name)
    : root(out_dir + "/" + name),
      calibration(root + "/calibration"),
      frames(root + "/frames"),
      labels(root + "/labels"),
      calibration_yaml(calibration + "/C.yaml"),
      trajectory_csv(calibration + "/trajectory.csv"),
      calibration_report_json(calibration + "/calibration_report.json"),
      calibration_step(root + "/" + kCalibrationStepJson),
      label_step(root + "/" + kLabelStepJson),
      session_json(root + "/" + kSessionJson) {}

void SessionDirs::UseCalibrationFolder(const std::string& folder) {
  calibration = folder;
  calibration_yaml = folder + "/C.yaml";
  trajectory_csv = folder + "/trajectory.csv";
  calibration_report_json = folder + "/calibration_report.json";
  calibration_step = folder + "/" + kCalibrationStepJson;
}

const char* StepRunName(StepRun run) {
  switch (run) {
    case StepRun::kOff:
      return "off";
    case StepRun::kRan:
      return "ran";
    case StepRun::kCached:
      return "cached";
    case StepRun::kFailed:
      return "failed";
  }
  return "?";
}

BatchSessionResult RunBatchSession(const BatchOptions& o, const io::SessionEntry& s,
                                   int label_threads,
                                   const std::function<void(const std::string&)>& step_done) {
  BatchSessionResult result;
  result.name = s.name;
  result.bag_path = s.bag_path;
  SessionDirs d(o.out_dir, s.name);
  if (!o.frames_cache_dir.empty()) d.frames = o.frames_cache_dir + "/" + s.name;
  if (!s.skip_reason.empty()) {
    // Listed but not run: its folder (if an earlier run made one) is left as it is.
    result.status = "skipped";
    result.reason = s.skip_reason;
    return result;
  }
  if (o.merge && !io::FileExists(d.session_json)) {
    result.stale = true;
    result.reason = "no result yet";
    return result;
  }
  if (!o.merge && io::FileExists(d.root)) {
    // Best effort: a temporary that cannot be removed only takes disk space.
    (void)io::RemoveStaleTemporaries(d.root, SessionRecordsLayout());
  }
  const Status status = RunSteps(o, s, d, label_threads, step_done, &result);
  result.status = status.ok() ? "ok" : "failed";
  result.reason = status.ok() ? "" : status.message();
  if (io::FileExists(d.root) && !o.merge) {
    const Status written = io::WriteFileAtomic(d.session_json, SessionResultJson(result));
    if (!written.ok() && status.ok()) {
      result.status = "failed";
      result.reason = written.message();
    }
  }
  return result;
}

std::string SessionResultJson(const BatchSessionResult& r) {
  Json j;
  j["tool"] = kBatchTool;
  j["name"] = r.name;
  j["status"] = r.status;
  j["reason"] = r.reason;
  j["bag"] = r.bag_path;
  j["bag_sha"] = r.bag_sha;
  j["calibrated"] = r.calibrated;
  j["calibration"] = Json::parse(r.calibration_json, nullptr, false);
  j["frames"] = r.frames;
  j["labeled_frames"] = r.labeled_frames;
  j["seconds"] = r.seconds;
  return j.dump(2) + "\n";
}

}  // namespace roughlabel::pipeline
