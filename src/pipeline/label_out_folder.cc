#include "label_out_folder.h"

#include <set>
#include <vector>

#include "label_outputs.h"
#include "roughlabel/core/version.h"
#include "roughlabel/io/files.h"
#include "roughlabel/io/fingerprint.h"
#include "roughlabel/io/label_layout.h"
#include "roughlabel/io/output_dir.h"
#include "roughlabel/io/rig_io.h"

namespace roughlabel::pipeline {
namespace {

using Json = nlohmann::ordered_json;

constexpr char kTool[] = "roughlabel label";
// Flags that never change an output byte, and the input paths (compared by content instead).
// The thresholds only decide whether a session is refused: a rerun with a lower one (after a
// refusal) resumes.
const std::set<std::string> kFlagsNotInIdentity = {"threads",
                                                   "progress",
                                                   "overwrite",
                                                   "bag",
                                                   "rig",
                                                   "out",
                                                   "calibration",
                                                   "trajectory",
                                                   "frames",
                                                   "json",
                                                   "seed",
                                                   "max_imu_tilt_deg",
                                                   "max_non_finite_fraction",
                                                   "max_stamp_gap_s",
                                                   "min_labeled_fraction"};

Json FileIdentity(const std::string& path) {
  if (path.empty()) return nullptr;
  Json j;
  j["path"] = path;
  const auto sum = io::FileChecksum(path);
  j["fnv1a64"] = sum.ok() ? *sum : "unreadable";
  return j;
}

// Every LabelOptions field that can change an output (library callers have no flags).
Json Settings(const LabelOptions& o) {
  Json s;
  s["imu_filter"] = imu::ImuFilterName(o.metric.filter);
  s["imu_window_samples"] = o.metric.window_samples;
  s["imu_gaussian_sigma_samples"] = o.metric.gaussian_sigma_samples;
  s["imu_band_hz"] = {o.metric.band_low_hz, o.metric.band_high_hz};
  s["imu_speed_normalize"] = o.speed_normalization.enabled;
  s["imu_speed_exponent"] =
      o.speed_normalization.exponent ? Json(*o.speed_normalization.exponent) : Json("fit");
  s["imu_speed_min_mps"] = o.speed_normalization.min_speed_mps;
  s["imu_speed_reference_mps"] = o.speed_normalization.reference_speed_mps;
  s["imu_classes"] = imu::ImuClassesName(o.classes);
  s["yaw_rate_source"] = YawRateSourceName(o.yaw_rate_source);
  s["sync"] = trajectory::SyncModeName(o.sync.mode);
  s["sync_max_gap_s"] = o.sync.max_gap_s;
  s["sync_camera_rate_hz"] = o.sync.camera_rate_hz;
  s["sync_imu_rate_hz"] = o.sync.imu_rate_hz;
  s["time_offset_override_s"] =
      o.time_offset_override_s ? Json(*o.time_offset_override_s) : Json(nullptr);
  s["path_clip"] = labeling::PathClipName(o.projection.clip);
  s["max_lookahead_s"] = o.projection.max_lookahead_s;
  s["start_width_px"] = o.labeler.start_width_px;
  s["shrink_px_per_point"] = o.labeler.shrink_px_per_point;
  // Only when not the thesis's: the identity of every earlier run stays valid.
  if (o.labeler.footprint != labeling::Footprint::kThesis) {
    s["footprint"] = labeling::FootprintName(o.labeler.footprint);
    s["vehicle_width_m"] = o.vehicle_width_m;  // 0: the rig's, which the identity holds
  }
  s["max_label_rows"] = o.labeler.max_label_rows;
  s["fill_gaps"] = o.labeler.fill_gaps;
  s["min_speed_mps"] = o.min_speed_mps;
  s["topics_override"] = {o.topics_override.imu, o.topics_override.odom, o.topics_override.image,
                          o.topics_override.depth, o.topics_override.camera_info};
  s["no_images"] = o.no_images;
  s["overlays"] = o.write_overlays;
  s["overlay_format"] = o.overlay_format;
  s["plots"] = o.write_plots;
  if (o.write_label_time) s["label_time"] = true;  // only when set: earlier identities hold
  s["max_frames"] = o.max_frames;
  s["p2p"] = o.p2p;
  s["p2p_radius_m"] = o.p2p_radius_m;
  s["p2p_mode"] = o.p2p_mode;
  s["p2p_include_query"] = o.p2p_include_query;
  s["p2p_neighbors"] = P2PNeighborsName(o.p2p_neighbors);
  // Only when p2p fuses depth (issue 20): a per-frame run's identity stays as it was. "p2p"
  // changes too, so that a folder made before fusion existed (no p2p_fusion key, which is
  // then not compared) is not resumed by a fused run.
  if (P2PFusionActive(o)) {
    s["p2p"] = "fused";
    Json fusion = {{"mode", P2PFusionName(o.p2p_fusion)}};
    fusion.update(P2PFusionParametersJson(o));  // after "mode": the identity's bytes as before
    s["p2p_fusion"] = fusion;
  }
  return s;
}

std::string Shown(const Json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

std::string BagText(const Json& bag) {
  if (!bag.is_object()) return "an unknown bag";
  return Shown(bag.value("path", Json("?"))) + " (" + Shown(bag.value("size_bytes", Json("?"))) +
         " bytes, fingerprint " + Shown(bag.value("fingerprint", Json("?"))) + ")";
}

std::string FileText(const Json& f, const char* what) {
  if (!f.is_object()) return std::string("no ") + what;
  return std::string(what) + " " + Shown(f.value("path", Json("?"))) + " (fnv1a64 " +
         Shown(f.value("fnv1a64", Json("?"))) + ")";
}

// What differs between the folder's identity and this run's, for people; empty if nothing.
std::vector<std::string> Differences(const Json& was, const Json& now) {
  std::vector<std::string> out;
  const Json& wb = was.contains("bag") ? was["bag"] : Json();
  const Json& nb = now["bag"];
  if (!wb.is_object() || wb.value("size_bytes", Json()) != nb["size_bytes"] ||
      wb.value("fingerprint", Json()) != nb["fingerprint"]) {
    out.push_back("was made from bag " + BagText(wb) + ", this run reads bag " + BagText(nb));
  }
  for (const char* key : {"rig", "calibration", "trajectory"}) {
    const Json w = was.value(key, Json());
    const Json& n = now[key];
    const Json wsum = w.is_object() ? w.value("fnv1a64", Json()) : Json();
    const Json nsum = n.is_object() ? n.value("fnv1a64", Json()) : Json();
    if (wsum != nsum) {
      out.push_back("was made with " + FileText(w, key) + ", this run has " + FileText(n, key));
    }
  }
  // With or without a frames folder (images/ a link or a folder). A folder made before
  // --frames existed has no "frames" key: it was made without one. Its path is not compared
  // (a moved frames folder of the same bag: the link is rewritten).
  const Json wf = was.value("frames", Json());
  const Json& nf = now["frames"];
  if (wf.is_null() != nf.is_null()) {
    const auto text = [](const Json& f) {
      return f.is_object() ? "--frames " + Shown(f.value("path", Json("?"))) +
                                 " (images/ links to its images)"
                           : std::string("no --frames (images/ is a folder)");
    };
    out.push_back("was made with " + text(wf) + ", this run has " + text(nf));
  }
  const size_t before_flags = out.size();
  for (const char* group : {"flags", "settings"}) {
    // The flags name what differs for people; the settings only when no flag differs
    // (library callers, or a setting without a flag).
    if (std::string(group) == "settings" && out.size() > before_flags) break;
    const Json w = was.value(group, Json::object());
    const Json& n = now[group];
    std::set<std::string> keys;
    for (const auto& [k, v] : w.items()) keys.insert(k);
    for (const auto& [k, v] : n.items()) keys.insert(k);
    const std::string dash = std::string(group) == "flags" ? "--" : "";
    for (const std::string& k : keys) {
      // A flag or setting the earlier run's roughlabel did not have is not compared: its
      // default reproduces what that version did.
      if (!w.contains(k)) continue;
      const Json wv = w.value(k, Json("(none)"));
      const Json nv = n.value(k, Json("(none)"));
      if (wv == nv) continue;
      out.push_back("was made with " + dash + k + "=" + Shown(wv) + ", this run has " + dash + k +
                    "=" + Shown(nv));
    }
  }
  return out;
}

std::string Joined(const std::vector<std::string>& parts, size_t most) {
  std::string s;
  for (size_t i = 0; i < parts.size() && i < most; ++i) s += (i ? "; " : "") + parts[i];
  if (parts.size() > most) s += "; and " + std::to_string(parts.size() - most) + " more";
  return s;
}

std::string Listed(const std::vector<std::string>& files) {
  std::string s;
  for (size_t i = 0; i < files.size() && i < 3; ++i) s += (i ? ", " : "") + files[i];
  if (files.size() > 3) s += ", ... (" + std::to_string(files.size()) + " files)";
  return s;
}

// The folder's manifest.json when it is a roughlabel label manifest; null otherwise.
Json ReadOwnManifest(const std::string& dir) {
  const auto text = io::ReadFile(io::LabelLayout(dir).Path(io::kManifestJson));
  if (!text.ok()) return nullptr;
  const Json j = Json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || j.value("tool", Json()) != kTool) return nullptr;
  return j;
}

}  // namespace

namespace {
// A rig (the calibration's when given) whose depth comes from a stereo pair: a right image
// and no depth topic, after the topic overrides. An unreadable rig is not one (the run
// reports it).
bool StereoOnlyRig(const LabelOptions& o) {
  const auto rig = io::LoadRig(o.calibration_path.empty() ? o.rig_path : o.calibration_path);
  if (!rig.ok()) return false;
  const std::string& depth =
      o.topics_override.depth.empty() ? rig->topics.depth : o.topics_override.depth;
  return depth.empty() && !rig->topics.right_image.empty();
}
}  // namespace

StatusOr<Json> LabelRunIdentity(const LabelOptions& o) {
  Json id;
  ROUGHLABEL_ASSIGN_OR_RETURN(const io::FileFingerprint bag, io::FingerprintFile(o.bag_path));
  id["bag"] = {
      {"path", o.bag_path}, {"size_bytes", bag.size_bytes}, {"fingerprint", bag.sampled_fnv1a64}};
  id["rig"] = FileIdentity(o.rig_path);
  id["calibration"] = FileIdentity(o.calibration_path);
  id["trajectory"] = FileIdentity(o.trajectory_path);
  // The frames folder must hold this bag's frames (ExtractFrames refuses another's), so its
  // bag fingerprint is the run's; what the folder decides is whether images/ is a link.
  id["frames"] = o.frames_dir.empty()
                     ? Json(nullptr)
                     : Json({{"path", o.frames_dir}, {"bag_fingerprint", bag.sampled_fnv1a64}});
  id["settings"] = Settings(o);
  // Since 2026-12-22 the occlusion check also runs on a stereo pair's depth with --p2p: a
  // changed value (not a new key, which an earlier folder would lack and so not compare) keeps
  // such a run from resuming a folder whose frames were labeled without the check.
  if (o.p2p && o.occlusion_check && StereoOnlyRig(o)) {
    id["settings"]["occlusion_check"] = "stereo_depth";
  }
  Json flags = Json::object();
  for (const auto& [k, v] : o.flags) {
    if (kFlagsNotInIdentity.count(k) == 0) flags[k] = v;
  }
  id["flags"] = flags;
  return id;
}

StatusOr<OutFolderPlan> PlanOutFolder(const LabelOptions& o) {
  OutFolderPlan plan;
  ROUGHLABEL_ASSIGN_OR_RETURN(plan.identity, LabelRunIdentity(o));
  const io::OutputLayout layout = io::LabelDirLayout();
  ROUGHLABEL_RETURN_IF_ERROR(
      io::CheckOutputDirIsNotInput({"`out_dir`", o.out_dir}, layout,
                                   {{"`bag_path`", o.bag_path},
                                    {"`rig_path`", o.rig_path},
                                    {"`calibration_path`", o.calibration_path},
                                    {"`trajectory_path`", o.trajectory_path}}));
  ROUGHLABEL_RETURN_IF_ERROR(
      io::CheckFoldersApart({"`out_dir`", o.out_dir}, {"`frames_dir`", o.frames_dir}));
  ROUGHLABEL_RETURN_IF_ERROR(io::CheckWritableDirectory(o.out_dir, "`out_dir`"));
  const std::string where = "`out_dir` " + o.out_dir;
  ROUGHLABEL_ASSIGN_OR_RETURN(const io::OutputDirScan scan, io::ScanOutputDir(o.out_dir, layout));
  if (scan.empty()) return plan;  // kStart
  const Json manifest = ReadOwnManifest(o.out_dir);
  if (manifest.is_null()) {
    if (!scan.foreign.empty()) {
      return Status::Error(where + " is not empty and is not a `roughlabel label` folder (no " +
                           "roughlabel manifest.json; it holds " + Listed(scan.foreign) +
                           "); choose a new or empty folder");
    }
    if (!o.overwrite) {
      return Status::Error(where + " holds label outputs (" + Listed(scan.owned) +
                           ") but no manifest.json, so what made them is unknown; pass "
                           "--overwrite to replace them or choose another folder");
    }
    plan.action = OutFolderAction::kOverwrite;
    return plan;
  }
  std::vector<std::string> differences;
  if (!manifest.contains("run_identity")) {
    differences.push_back("was made by roughlabel " + Shown(manifest.value("version", Json("?"))) +
                          ", which did not record what its outputs were made from");
  } else {
    differences = Differences(manifest["run_identity"], plan.identity);
  }
  if (differences.empty()) {
    plan.action = OutFolderAction::kResume;
    return plan;
  }
  if (!o.overwrite) {
    return Status::Error(where + " " + Joined(differences, 3) +
                         "; use another --out, or --overwrite to replace its outputs");
  }
  plan.action = OutFolderAction::kOverwrite;
  return plan;
}

std::string IncompleteManifestJson(const Json& identity) {
  Json j;
  j["tool"] = kTool;
  j["version"] = kVersion;
  j["complete"] = false;
  j["run_identity"] = identity;
  return j.dump(2) + "\n";
}

Status PrepareOutFolder(const LabelOptions& o, const OutFolderPlan& plan) {
  const io::OutputLayout layout = io::LabelDirLayout();
  if (plan.action == OutFolderAction::kOverwrite) {
    ROUGHLABEL_RETURN_IF_ERROR(io::RemoveOwnedOutputs(o.out_dir, layout));
  }
  if (plan.action == OutFolderAction::kResume) {
    ROUGHLABEL_RETURN_IF_ERROR(io::RemoveStaleTemporaries(o.out_dir, layout).status());
  }
  ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(o.out_dir));
  return io::WriteFileAtomic(io::LabelLayout(o.out_dir).Path(io::kManifestJson),
                             IncompleteManifestJson(plan.identity));
}

}  // namespace roughlabel::pipeline
