#include "roughlabel/pipeline/extract_frames.h"

#include <atomic>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "frame_rectification.h"
#include "label_job_pool.h"
#include "label_outputs.h"
#include "roughlabel/core/options_check.h"
#include "roughlabel/core/version.h"
#include "roughlabel/io/bag_reader.h"
#include "roughlabel/io/files.h"
#include "roughlabel/io/fingerprint.h"
#include "roughlabel/io/output_dir.h"

namespace roughlabel::pipeline {
namespace {

using Json = nlohmann::ordered_json;

constexpr char kTool[] = "roughlabel frames";

enum class Action { kStart, kResume, kReuse, kOverwrite };

std::string ManifestPath(const std::string& dir) { return dir + "/" + io::kFramesManifestJson; }

Json Identity(const ExtractFramesOptions& o, const io::FileFingerprint& bag,
              const std::string& rectified_from) {
  Json id;
  id["bag"] = {
      {"path", o.bag_path}, {"size_bytes", bag.size_bytes}, {"fingerprint", bag.sampled_fnv1a64}};
  id["image_topic"] = o.image_topic;
  // Only for distorted images, so that folders of rectified bags keep their identity.
  if (!rectified_from.empty()) id["rectified_from"] = rectified_from;
  return id;
}

std::string Shown(const Json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

std::string Described(const Json& id) {
  if (!id.is_object()) return "an unknown bag";
  const Json bag = id.value("bag", Json::object());
  return "bag " + Shown(bag.value("path", Json("?"))) + " (" +
         Shown(bag.value("size_bytes", Json("?"))) + " bytes, fingerprint " +
         Shown(bag.value("fingerprint", Json("?"))) + "), image topic " +
         Shown(id.value("image_topic", Json("?")));
}

// The same bag (size and sampled fingerprint; not its path) and image topic.
bool SameIdentity(const Json& was, const Json& now) {
  if (!was.is_object() || !was.contains("bag") || !was["bag"].is_object()) return false;
  const Json& wb = was["bag"];
  const Json& nb = now["bag"];
  return wb.value("size_bytes", Json()) == nb["size_bytes"] &&
         wb.value("fingerprint", Json()) == nb["fingerprint"] &&
         was.value("image_topic", Json()) == now["image_topic"] &&
         was.value("rectified_from", Json()) == now.value("rectified_from", Json());
}

// The folder's manifest.json when it is a frames manifest; null otherwise.
Json ReadOwnManifest(const std::string& dir) {
  const auto text = io::ReadFile(ManifestPath(dir));
  if (!text.ok()) return nullptr;
  const Json j = Json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || j.value("tool", Json()) != kTool) return nullptr;
  return j;
}

Json StampsJson(const StampStats& s) {
  return {{"count", s.count},
          {"out_of_order", s.out_of_order},
          {"duplicates", s.duplicates},
          {"zero_stamps", s.zero_stamps}};
}

std::string IncompleteManifest(const Json& identity) {
  Json j;
  j["tool"] = kTool;
  j["version"] = kVersion;
  j["complete"] = false;
  j["identity"] = identity;
  return j.dump(2) + "\n";
}

std::string CompleteManifest(const Json& identity, const ExtractedFrames& e) {
  Json j;
  j["tool"] = kTool;
  j["version"] = kVersion;
  j["complete"] = true;
  j["identity"] = identity;
  j["frames"] = e.rows.size();
  j["image_stamps"] = StampsJson(e.image_stamps);
  j["bag_checksum"] = {{"method", e.bag_checksum_method}, {"value", e.bag_checksum}};
  return j.dump(2) + "\n";
}

// A complete manifest's contents with its index; an error when something is missing or damaged
// (then the folder is extracted again, keeping the frames that are there).
StatusOr<ExtractedFrames> ReadComplete(const std::string& dir, const Json& manifest) {
  ExtractedFrames e;
  e.frames_dir = dir;
  const std::string where = "`frames_dir` " + dir;
  const Json stamps = manifest.value("image_stamps", Json());
  const Json sum = manifest.value("bag_checksum", Json());
  if (!stamps.is_object() || !sum.is_object() || !manifest.value("frames", Json()).is_number()) {
    return Status::Error(where + ": " + io::kFramesManifestJson +
                         " says complete but lacks frames, image_stamps or bag_checksum");
  }
  try {
    e.image_stamps.count = stamps.at("count").get<int>();
    e.image_stamps.out_of_order = stamps.at("out_of_order").get<int>();
    e.image_stamps.duplicates = stamps.at("duplicates").get<int>();
    e.image_stamps.zero_stamps = stamps.at("zero_stamps").get<int>();
    e.bag_checksum_method = sum.at("method").get<std::string>();
    e.bag_checksum = sum.at("value").get<std::string>();
  } catch (const std::exception&) {
    return Status::Error(where + ": " + io::kFramesManifestJson +
                         " has a malformed image_stamps or bag_checksum");
  }
  ROUGHLABEL_ASSIGN_OR_RETURN(e.rows, io::ReadFramesIndexCsv(dir));
  if (e.rows.size() != manifest["frames"].get<size_t>()) {
    return Status::Error(where + ": " + io::kFramesIndexCsv + " has " +
                         std::to_string(e.rows.size()) + " rows, the manifest says " +
                         Shown(manifest["frames"]) + " frames");
  }
  for (const io::FramesIndexRow& r : e.rows) {
    if (!io::FileExists(io::FramesImagePath(dir, r.index))) {
      return Status::Error(where + ": " + io::FramesImagePath(dir, r.index) + " is missing");
    }
  }
  return e;
}

std::string Listed(const std::vector<std::string>& files) {
  std::string s;
  for (size_t i = 0; i < files.size() && i < 3; ++i) s += (i ? ", " : "") + files[i];
  if (files.size() > 3) s += ", ... (" + std::to_string(files.size()) + " files)";
  return s;
}

// What to do with the folder, or why it is refused. `manifest` receives a frames manifest.
StatusOr<Action> Plan(const ExtractFramesOptions& o, const Json& identity, Json* manifest) {
  const io::OutputLayout layout = io::FramesDirLayout();
  ROUGHLABEL_RETURN_IF_ERROR(io::CheckOutputDirIsNotInput({"`frames_dir`", o.frames_dir}, layout,
                                                          {{"`bag_path`", o.bag_path}}));
  ROUGHLABEL_RETURN_IF_ERROR(io::CheckWritableDirectory(o.frames_dir, "`frames_dir`"));
  ROUGHLABEL_ASSIGN_OR_RETURN(const io::OutputDirScan scan,
                              io::ScanOutputDir(o.frames_dir, layout));
  if (scan.empty()) return Action::kStart;
  const std::string where = "`frames_dir` " + o.frames_dir;
  *manifest = ReadOwnManifest(o.frames_dir);
  if (manifest->is_null()) {
    if (!scan.foreign.empty()) {
      return Status::Error(where + " is not empty and is not a frames folder (no roughlabel " +
                           "frames manifest.json; it holds " + Listed(scan.foreign) +
                           "); choose a new or empty folder");
    }
    if (!o.overwrite) {
      return Status::Error(where + " holds frames (" + Listed(scan.owned) +
                           ") but no manifest.json, so which bag they come from is unknown; "
                           "delete them or choose another folder");
    }
    return Action::kOverwrite;
  }
  const Json was = manifest->value("identity", Json());
  if (!SameIdentity(was, identity)) {
    if (o.overwrite) return Action::kOverwrite;
    return Status::Error(where + " was extracted from " + Described(was) + ", this run reads " +
                         Described(identity) +
                         "; use one frames folder per bag and image topic (another folder, or "
                         "delete this one)");
  }
  return manifest->value("complete", false) ? Action::kReuse : Action::kResume;
}

Status Prepare(const ExtractFramesOptions& o, Action action, const Json& identity) {
  const io::OutputLayout layout = io::FramesDirLayout();
  if (action == Action::kOverwrite) {
    ROUGHLABEL_RETURN_IF_ERROR(io::RemoveOwnedOutputs(o.frames_dir, layout));
  }
  if (action == Action::kResume) {
    ROUGHLABEL_RETURN_IF_ERROR(io::RemoveStaleTemporaries(o.frames_dir, layout).status());
  }
  ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(o.frames_dir + "/" + io::kFramesImagesDir));
  return io::WriteFileAtomic(ManifestPath(o.frames_dir), IncompleteManifest(identity));
}

// Decodes every image of the topic and writes the PNGs that are not there yet.
Status Extract(const ExtractFramesOptions& o, const io::BagReader& bag, const Rectifier& rectifier,
               ExtractedFrames* e) {
  std::atomic<int> written{0};
  JobPool pool(ResolveThreads(o.threads));
  auto visit = [&](const io::ImageFrame& frame, const io::ImageFrame*) -> Status {
    e->rows.push_back({frame.index, frame.stamp_s, frame.image.cols, frame.image.rows});
    std::string path = io::FramesImagePath(o.frames_dir, frame.index);
    if (io::FileExists(path)) return Status::Ok();
    return pool.Submit([path = std::move(path), image = frame.image, &written]() -> Status {
      // zlib level 1, as label's images/ (label_session.cc): the same bytes.
      ROUGHLABEL_RETURN_IF_ERROR(
          io::WriteImageAtomic(path, image, {cv::IMWRITE_PNG_COMPRESSION, 1}));
      ++written;
      return Status::Ok();
    });
  };
  const Status read =
      bag.ForEachFrame(o.image_topic, "", Rectified(rectifier, visit), 0.02, &e->image_stamps);
  const Status wrote = pool.Finish();
  ROUGHLABEL_RETURN_IF_ERROR(read);
  ROUGHLABEL_RETURN_IF_ERROR(wrote);
  e->frames_written = written.load();
  if (e->rows.empty()) {
    return Status::Error("image topic " + o.image_topic + " in " + o.bag_path +
                         " has no frames to extract (check --topic_image)");
  }
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto sum, BagChecksum(o.bag_path));
  e->bag_checksum_method = sum.first;
  e->bag_checksum = sum.second;
  return Status::Ok();
}

}  // namespace

StatusOr<ExtractedFrames> ExtractFrames(const ExtractFramesOptions& o) {
  if (o.bag_path.empty()) return Status::Error("`bag_path` is required (a ROS1 bag)");
  if (o.image_topic.empty()) return Status::Error("`image_topic` is required");
  if (o.frames_dir.empty()) return Status::Error("`frames_dir` is required (a folder)");
  ROUGHLABEL_ASSIGN_OR_RETURN(const io::FileFingerprint bag, io::FingerprintFile(o.bag_path));
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto reader, io::BagReader::Open(o.bag_path));
  Rectifier rectifier;
  if (!o.camera_info_topic.empty()) {
    ROUGHLABEL_ASSIGN_OR_RETURN(const auto info, reader->ReadCameraInfo(o.camera_info_topic));
    if (NeedsRectification(info, o.rig)) {
      ROUGHLABEL_ASSIGN_OR_RETURN(const io::ResolvedCamera camera,
                                  io::ResolveCamera(info, o.rig, o.bag_path));
      ROUGHLABEL_ASSIGN_OR_RETURN(
          rectifier, RectifierFor(info, o.rig, camera, o.camera_info_topic, o.bag_path));
    }
  }
  const Json identity = Identity(o, bag, DescribeRectification(rectifier));
  Json manifest;
  ROUGHLABEL_ASSIGN_OR_RETURN(Action action, Plan(o, identity, &manifest));
  if (action == Action::kReuse) {
    auto complete = ReadComplete(o.frames_dir, manifest);
    if (complete.ok()) return complete;
    // A frame or the index was removed since: extract again, keeping what is there.
    action = Action::kResume;
  }
  // The topic is checked before the folder is touched.
  ROUGHLABEL_RETURN_IF_ERROR(
      reader->RequireTopic(o.image_topic, {"sensor_msgs/Image", "sensor_msgs/CompressedImage"}));
  if (o.progress) {
    std::cerr << "label: extracting the frames of " << o.image_topic << " into " << o.frames_dir
              << std::endl;
  }
  ROUGHLABEL_RETURN_IF_ERROR(Prepare(o, action, identity));
  ExtractedFrames e;
  e.frames_dir = o.frames_dir;
  e.extracted = true;
  ROUGHLABEL_RETURN_IF_ERROR(Extract(o, *reader, rectifier, &e));
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteFramesIndexCsv(o.frames_dir, e.rows));
  ROUGHLABEL_RETURN_IF_ERROR(
      io::WriteFileAtomic(ManifestPath(o.frames_dir), CompleteManifest(identity, e)));
  return e;
}

}  // namespace roughlabel::pipeline
