#include "roughlabel/pipeline/label_session.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <vector>

#include "frame_rectification.h"
#include "label_job_pool.h"
#include "label_out_folder.h"
#include "label_outputs.h"
#include "label_p2p.h"
#include "label_signals.h"
#include "roughlabel/core/options_check.h"
#include "roughlabel/core/stopwatch.h"
#include "roughlabel/io/bag_reader.h"
#include "roughlabel/io/calibration_verdict.h"
#include "roughlabel/io/files.h"
#include "roughlabel/io/label_layout.h"
#include "roughlabel/io/rig_io.h"
#include "roughlabel/io/session_inputs.h"
#include "roughlabel/labeling/frame_labeler.h"
#include "roughlabel/labeling/render.h"
#include "roughlabel/pipeline/extract_frames.h"
#include "roughlabel/pointcloud/depth_fusion.h"
#include "roughlabel/pointcloud/roughness.h"
#include "stereo_frames.h"

namespace roughlabel::pipeline {
namespace {

using internal::CheckOptions;
using internal::ComputePath;
using internal::LoadRig;
using internal::ReadSignals;
using internal::Session;
using internal::WriteSignalOutputs;

using Clock = std::chrono::steady_clock;

// Seconds since the last Lap() (or the construction).
class Laps {
 public:
  double Lap() {
    const auto now = Clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

 private:
  Clock::time_point last_ = Clock::now();
};

// Seconds summed over the pool's threads.
class AtomicSeconds {
 public:
  void Add(Clock::time_point t0) {
    ns_.fetch_add(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count(),
                  std::memory_order_relaxed);
  }
  double seconds() const { return 1e-9 * static_cast<double>(ns_.load()); }

 private:
  std::atomic<int64_t> ns_{0};
};

// The worker seconds of one run's frame jobs (LabelStageTimes::job_*).
struct JobTimes {
  AtomicSeconds images, overlay, p2p;
};

class Progress {
 public:
  Progress(bool enabled, double t_begin, double t_end)
      : enabled_(enabled), t_begin_(t_begin), t_end_(t_end), start_(Clock::now()), last_(start_) {}
  void Update(int frames_done, double stamp_s) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_).count() < 2.0) return;
    last_ = now;
    const double elapsed = SecondsSince(start_);
    const double fraction =
        t_end_ > t_begin_ ? std::clamp((stamp_s - t_begin_) / (t_end_ - t_begin_), 0.0, 1.0) : 0.0;
    char buf[200];
    if (fraction > 0.0) {
      std::snprintf(buf, sizeof(buf),
                    "label: %d frames, %.1f frames/s, %.0f%% of the bag, ETA %.0f s", frames_done,
                    frames_done / elapsed, 100.0 * fraction, elapsed * (1.0 - fraction) / fraction);
    } else {
      std::snprintf(buf, sizeof(buf), "label: %d frames, %.1f frames/s", frames_done,
                    frames_done / elapsed);
    }
    std::cerr << buf << std::endl;
  }

 private:
  bool enabled_;
  double t_begin_, t_end_;
  Clock::time_point start_, last_;
};

// What every frame shares, fixed before the first one is read.
struct FrameSetup {
  FrameSetup(const LabelOptions& options, const Session& session)
      : o(options), s(session), out(options.out_dir) {}
  const LabelOptions& o;
  const Session& s;
  io::LabelLayout out;
  io::ResolvedCamera camera;
  trajectory::SyncOptions sync;
  labeling::FrameLabelerOptions labeler;
  bool categorical = true;
  int p2p_no_information = 4;  // value of labels_p2p where there is no point-to-plane class
  std::optional<P2PSettings> p2p;
  bool occlusion = false;  // the occlusion check runs (requested and the bag has depth)
  int threads = 1;         // of the job pool
  // With frames_dir: the extraction (its index, image stamps, the bag's checksum).
  std::optional<ExtractedFrames> frames;
  Rectifier rectifier;  // null: the bag's images are rectified already
  // With --p2p, a rig naming a right image and no depth topic: depth from the pair (issue 18).
  std::optional<StereoSource> stereo;
};

StatusOr<FrameSetup> SetUpFrames(const LabelOptions& o, const io::BagReader& bag, const Session& s,
                                 const std::optional<P2PSettings>& p2p, LabelSummary* summary) {
  FrameSetup f(o, s);
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto info, bag.ReadCameraInfo(s.rig.topics.camera_info));
  ROUGHLABEL_ASSIGN_OR_RETURN(f.camera, io::ResolveCamera(info, s.rig, o.bag_path));
  summary->used_camera_info = f.camera.from_camera_info();
  ROUGHLABEL_ASSIGN_OR_RETURN(
      f.rectifier, RectifierFor(info, s.rig, f.camera, s.rig.topics.camera_info, o.bag_path));
  summary->rectified_from = DescribeRectification(f.rectifier);
  f.sync = o.sync;
  f.sync.time_offset_s = o.time_offset_override_s.value_or(s.rig.time_offset_s);
  if (!std::isfinite(f.sync.time_offset_s)) {
    return Status::Error("the camera-IMU time offset is " + std::to_string(f.sync.time_offset_s) +
                         " (from " +
                         (o.calibration_path.empty() ? o.rig_path : o.calibration_path) +
                         "); set a finite time_offset_s there");
  }
  f.labeler.projection = o.projection;
  f.labeler.projection.path_height_m = s.rig.path_height_m;
  f.labeler.labeler = o.labeler;
  f.labeler.labeler.classes = o.classes;
  f.labeler.labeler.record_time = o.write_label_time;
  if (o.labeler.footprint == labeling::Footprint::kMetric) {
    f.labeler.projection.track_half_width_m = 0.5 * VehicleWidthM(o, s.rig);
  }
  f.labeler.min_speed_mps = o.min_speed_mps;
  f.categorical = o.classes != imu::ImuClasses::kContinuous;
  f.p2p_no_information = f.categorical ? imu::NumClasses(o.classes) : 4;
  f.threads = ResolveThreads(o.threads);
  f.p2p = p2p;
  if (f.p2p) ROUGHLABEL_RETURN_IF_ERROR(SetP2PCamera(o, f.camera.camera, &*f.p2p));
  if (f.p2p) {
    ROUGHLABEL_ASSIGN_OR_RETURN(
        f.stereo, StereoSourceFor(bag, s.rig, f.camera, f.rectifier, o.stereo, o.bag_path));
    if (f.stereo) summary->stereo_depth_from = f.stereo->Describe();
  }
  if (f.p2p && f.p2p->fusion) {
    // The ground's up direction (robot +z) in the camera frame, for the views' alignment.
    f.p2p->fusion->depth.ground_normal = s.rig.cam_from_robot.linear() * Eigen::Vector3d::UnitZ();
    f.p2p->fusion->depth.align = o.p2p_fusion_align;
  }
  // The pool already runs frames in parallel.
  if (f.p2p && f.threads > 1) f.p2p->roughness.num_threads = 1;
  if (o.occlusion_check) {
    const std::string& depth = s.rig.topics.depth;
    if (f.stereo) {
      // With --p2p the pair's depth is computed anyway; without it SGBM is not run for this.
      f.occlusion = true;
      summary->occlusion_active = true;
      summary->occlusion_note = "on: depth from the " + f.stereo->Describe();
    } else if (depth.empty()) {
      summary->occlusion_note =
          s.rig.topics.right_image.empty()
              ? "off: the rig names no depth topic"
              : "off: the rig names no depth topic, and the stereo pair's depth is computed "
                "only with --p2p";
    } else if (!bag.RequireTopic(depth, {"sensor_msgs/Image"}).ok()) {
      summary->occlusion_note = "off: the bag has no sensor_msgs/Image depth topic " + depth;
    } else {
      f.occlusion = true;
      summary->occlusion_active = true;
      summary->occlusion_note = "on: depth from " + depth;
    }
  } else {
    summary->occlusion_note = "off: occlusion_check is false";
  }
  return f;
}

// OUT/images -> the frames folder's images, relative (the two folders can move together),
// made under a temporary name and renamed over an earlier link: never a half-made link.
Status LinkImages(const FrameSetup& f) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path out = fs::weakly_canonical(fs::absolute(f.o.out_dir), ec);
  const fs::path images =
      fs::weakly_canonical(fs::absolute(f.frames->frames_dir) / io::kFramesImagesDir, ec);
  const fs::path target = images.lexically_relative(out);
  const std::string link = f.out.Path(io::kImagesDir);
  const fs::file_status st = fs::symlink_status(link, ec);
  if (fs::is_symlink(st) && fs::read_symlink(link, ec) == target) return Status::Ok();
  if (fs::exists(st) && !fs::is_symlink(st)) {
    return Status::Error("`out_dir` " + f.o.out_dir +
                         " has an images folder (from a run without `frames_dir`) where the "
                         "link to the frames folder goes; pass --overwrite to replace it");
  }
  const std::string temp = link + ".tmp" + std::to_string(getpid());
  fs::remove(temp, ec);
  fs::create_directory_symlink(target, temp, ec);
  if (ec) return Status::Error("cannot make the link " + link + ": " + ec.message());
  fs::rename(temp, link, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(temp, ec);
    return Status::Error("cannot move the link " + temp + " to " + link + ": " + why);
  }
  return Status::Ok();
}

Status MakeFrameDirs(const FrameSetup& f) {
  std::vector<const char*> dirs = {io::kLabelsImuValueDir, io::kVelocityMaskDir};
  if (f.frames) {
    ROUGHLABEL_RETURN_IF_ERROR(LinkImages(f));
  } else {
    dirs.push_back(io::kImagesDir);
  }
  if (f.categorical) dirs.push_back(io::kLabelsImuDir);
  if (f.o.write_label_time) dirs.push_back(io::kLabelsTimeDir);
  if (f.o.write_overlays) dirs.push_back(io::kOverlaysDir);
  if (f.p2p) {
    dirs.push_back(io::kLabelsP2PDir);
    dirs.push_back(io::kP2PDistanceDir);
    if (f.o.write_overlays) dirs.push_back(io::kOverlaysP2PDir);
  }
  for (const char* d : dirs) ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(f.out.Path(d)));
  return Status::Ok();
}

// A size mismatch means the wrong topic or camera model: every label would be off.
// `width` x `height` is the colour image's (the frames folder's index gives it undecoded).
Status CheckFrameSizes(const FrameSetup& f, int index, int width, int height,
                       const io::ImageFrame* depth) {
  const PinholeCamera& camera = f.camera.camera;
  if (width != camera.width || height != camera.height) {
    return Status::Error("image " + std::to_string(index) + " on " + f.s.rig.topics.image + " is " +
                         std::to_string(width) + "x" + std::to_string(height) + " but " +
                         f.camera.size_source + " says " + std::to_string(camera.width) + "x" +
                         std::to_string(camera.height) + "; check the topics in the rig file");
  }
  if (depth != nullptr && depth->image.size() != cv::Size(width, height)) {
    return Status::Error(
        "depth image on " + f.s.rig.topics.depth + " at stamp " + std::to_string(depth->stamp_s) +
        " is " + std::to_string(depth->image.cols) + "x" + std::to_string(depth->image.rows) +
        ", the colour image is " + std::to_string(width) + "x" + std::to_string(height) +
        "; roughlabel needs depth registered to the colour camera");
  }
  return Status::Ok();
}

// Decodes the first frame (and its depth with --p2p) and checks its size, so that a bag
// without images or with wrong camera topics fails before anything is written.
Status ProbeFirstFrame(const FrameSetup& f, const io::BagReader& bag) {
  const RigTopics& t = f.s.rig.topics;
  ROUGHLABEL_RETURN_IF_ERROR(
      bag.RequireTopic(t.image, {"sensor_msgs/Image", "sensor_msgs/CompressedImage"}));
  if (f.p2p && !f.stereo)
    ROUGHLABEL_RETURN_IF_ERROR(
        bag.RequireTopic(t.depth, {"sensor_msgs/Image", "sensor_msgs/CompressedImage"}));
  bool seen = false;
  // With stereo the first pair is matched too: a pair SGBM refuses fails here.
  const Status read = ForEachFrameWithDepth(
      bag, t.image, f.p2p ? t.depth : "", f.p2p ? f.stereo : std::nullopt, nullptr,
      [&](const io::ImageFrame& frame, const io::ImageFrame* depth) -> Status {
        ROUGHLABEL_RETURN_IF_ERROR(
            CheckFrameSizes(f, frame.index, frame.image.cols, frame.image.rows, depth));
        seen = true;
        return Status::Error("first frame checked");  // stops the reading
      });
  if (seen) return Status::Ok();
  if (!read.ok()) return read;
  return Status::Error("image topic " + t.image + " in " + f.o.bag_path +
                       " has no frames to label (check --topic_image)");
}

// The frame's row of frames.csv and its label (labeling::LabelFrame).
labeling::FrameLabel DecideFrame(const FrameSetup& f, const io::ImageFrame& frame,
                                 io::FrameRow* row) {
  row->index = frame.index;
  row->stamp_s = frame.stamp_s;
  row->corrected_stamp_s = frame.stamp_s + f.sync.time_offset_s;
  const int start = trajectory::StartIndex(f.s.path, frame.index, frame.stamp_s, f.sync);
  row->start_index = start;
  labeling::FrameLabel label = labeling::LabelFrame(
      f.s.path, f.s.metric, f.s.speed, start, f.s.rig.cam_from_robot, f.camera.camera, f.labeler);
  row->mean_speed_mps = label.mean_speed_mps;
  row->labeled_pixels = label.labeled_pixels;
  row->reason = label.reason;
  return label;
}

// The occlusion check of a labeled frame (labeling/occlusion.h), on the reading thread: its
// counts and whether the frame keeps a label are decided before its files are written.
void CheckOcclusion(const FrameSetup& f, const io::ImageFrame* depth, labeling::FrameLabel* label,
                    io::FrameRow* row, LabelSummary* summary) {
  if (depth == nullptr || depth->image.size() != label->labels.metric.size() ||
      depth->image.type() != CV_32FC1) {
    ++summary->occlusion_frames_without_depth;
    return;
  }
  ++summary->occlusion_frames_checked;
  const int no_information =
      f.categorical ? static_cast<int>(imu::NoInformationValue(f.o.classes)) : 0;
  const int cleared =
      labeling::ClearOccludedPixels(depth->image, f.o.occlusion, no_information, &label->labels);
  summary->occluded_pixels += cleared;
  label->labeled_pixels = label->labels.labeled_pixels;
  row->labeled_pixels = label->labeled_pixels;
  if (label->labeled_pixels == 0) {
    label->reason = labeling::kReasonPathOccluded;
    row->reason = label->reason;
  }
}

// A labeled frame's images, written by a pool worker.
struct FrameJob {
  int index = 0;
  cv::Mat image;            // empty when relabeling from a frames folder
  std::string image_path;   // then the frame's PNG there, read only for an overlay
  bool have_depth = false;  // a depth frame was paired with the image
  cv::Mat depth_image;
  // Depth fusion: the window's other frames' depth, moved into this frame's camera.
  std::vector<pointcloud::DepthView> views;
  std::shared_ptr<const labeling::LabelResult> labels;
  std::vector<cv::Point2d> path_px;
  io::FrameRow* row = nullptr;  // in a std::deque: stable while more rows are added
};

// Writes one frame's files that are not there yet (a rerun skips finished frames).
class FrameFiles {
 public:
  FrameFiles(const io::LabelLayout& out, int index) : out_(out), index_(index) {}
  std::string Path(const char* folder, const std::string& ext) const {
    return out_.FramePath(folder, index_, ext);
  }
  bool Exists(const char* folder, const std::string& ext) const {
    return io::FileExists(Path(folder, ext));
  }
  Status Put(const char* folder, const std::string& ext, const cv::Mat& image,
             const std::vector<int>& params = {}) {
    const std::string path = Path(folder, ext);
    if (io::FileExists(path)) return Status::Ok();
    ROUGHLABEL_RETURN_IF_ERROR(io::WriteImageAtomic(path, image, params));
    ++written_;
    return Status::Ok();
  }
  int written() const { return written_; }

 private:
  const io::LabelLayout& out_;
  const int index_;
  int written_ = 0;
};

// `overlay_image()` gives the frame for the p2p overlay (read once, when needed).
Status WriteP2PFiles(const FrameSetup& f, const FrameJob& job,
                     const std::function<StatusOr<cv::Mat>()>& overlay_image, FrameFiles* files) {
  if (!job.have_depth || job.depth_image.size() != job.image.size()) {
    job.row->p2p_note = !job.have_depth ? "no_depth" : "depth_size_mismatch";
    return Status::Ok();
  }
  const std::string overlay_ext = "." + f.o.overlay_format;
  auto put_overlay = [&](const cv::Mat& classes) -> Status {
    if (!f.o.write_overlays || files->Exists(io::kOverlaysP2PDir, overlay_ext)) {
      return Status::Ok();
    }
    ROUGHLABEL_ASSIGN_OR_RETURN(const cv::Mat image, overlay_image());
    return files->Put(
        io::kOverlaysP2PDir, overlay_ext,
        labeling::RenderClassOverlay(image, classes, f.p2p_no_information, job.path_px));
  };
  if (files->Exists(io::kLabelsP2PDir, ".png") && files->Exists(io::kP2PDistanceDir, ".tiff")) {
    // Done by an earlier (killed) run: its count, from its classes, as a clean run writes it.
    const auto classes = io::ReadImage(files->Path(io::kLabelsP2PDir, ".png"));
    if (!classes.ok()) {
      return classes.status().WithContext("frame " + std::to_string(job.index) +
                                          " of an earlier run (delete the file and rerun)");
    }
    job.row->p2p_pixels = cv::countNonZero(*classes != f.p2p_no_information);
    return put_overlay(*classes);
  }
  const cv::Mat mask = job.labels->metric == job.labels->metric;  // not NaN -> 255
  auto p2p = ComputeP2PLabels(job.depth_image, f.camera.camera, mask, f.p2p_no_information, *f.p2p,
                              f.p2p->fusion ? &job.views : nullptr);
  if (!p2p.ok()) {
    return p2p.status().WithContext("frame " + std::to_string(job.index) + " (point-to-plane)");
  }
  job.row->p2p_pixels = p2p->valued_pixels;
  // The overlay before the labels: a run killed in between redoes the frame with both.
  ROUGHLABEL_RETURN_IF_ERROR(put_overlay(p2p->classes));
  ROUGHLABEL_RETURN_IF_ERROR(files->Put(io::kLabelsP2PDir, ".png", p2p->classes));
  return files->Put(io::kP2PDistanceDir, ".tiff", p2p->distance_m);
}

Status WriteFrameFiles(const FrameSetup& f, const FrameJob& job, std::atomic<int>* already_done,
                       JobTimes* times) {
  const LabelOptions& o = f.o;
  const labeling::LabelResult& labels = *job.labels;
  FrameFiles files(f.out, job.index);
  auto t0 = Clock::now();
  // zlib level 1: ~30 % faster than the default 3 for ~4 % more bytes. With a frames folder
  // images/ links to its copy (extract_frames.cc writes the same bytes).
  if (!f.frames) {
    ROUGHLABEL_RETURN_IF_ERROR(
        files.Put(io::kImagesDir, ".png", job.image, {cv::IMWRITE_PNG_COMPRESSION, 1}));
  }
  if (f.categorical)
    ROUGHLABEL_RETURN_IF_ERROR(files.Put(io::kLabelsImuDir, ".png", labels.classes));
  ROUGHLABEL_RETURN_IF_ERROR(files.Put(io::kLabelsImuValueDir, ".tiff", labels.metric));
  ROUGHLABEL_RETURN_IF_ERROR(
      files.Put(io::kVelocityMaskDir, ".tiff",
                labeling::VelocityMask(labels.metric, job.row->mean_speed_mps)));
  if (o.write_label_time) {
    // time_s counts from the frame's sample on the path; the file from its corrected stamp.
    const double offset_s = f.s.path[job.row->start_index].t_s - job.row->corrected_stamp_s;
    ROUGHLABEL_RETURN_IF_ERROR(
        files.Put(io::kLabelsTimeDir, ".tiff", labeling::LabelTimeImage(labels, offset_s)));
  }
  times->images.Add(t0);
  t0 = Clock::now();
  const std::string overlay_ext = "." + o.overlay_format;
  cv::Mat image = job.image;
  auto overlay_image = [&]() -> StatusOr<cv::Mat> {
    if (image.empty()) {  // with a frames folder: its copy
      auto read = io::ReadImage(job.image_path);
      if (!read.ok()) {
        return read.status().WithContext("frame " + std::to_string(job.index) +
                                         " of `frames_dir` (delete the folder and rerun)");
      }
      image = *read;
    }
    return image;
  };
  if (o.write_overlays && !files.Exists(io::kOverlaysDir, overlay_ext)) {
    ROUGHLABEL_ASSIGN_OR_RETURN(const cv::Mat base, overlay_image());
    ROUGHLABEL_RETURN_IF_ERROR(
        files.Put(io::kOverlaysDir, overlay_ext,
                  labeling::RenderOverlay(base, labels.metric, o.classes, job.path_px)));
  }
  times->overlay.Add(t0);
  if (f.p2p) {
    t0 = Clock::now();
    ROUGHLABEL_RETURN_IF_ERROR(WriteP2PFiles(f, job, overlay_image, &files));
    times->p2p.Add(t0);
  }
  if (files.written() == 0) ++*already_done;
  return Status::Ok();
}

FrameJob MakeFrameJob(const io::ImageFrame& frame, const io::ImageFrame* depth,
                      labeling::FrameLabel label, io::FrameRow* row) {
  FrameJob job;
  job.index = frame.index;
  job.image = frame.image;
  if (depth != nullptr) {
    job.depth_image = depth->image;
    job.have_depth = true;
  }
  job.path_px.reserve(label.projected.size());
  for (const auto& p : label.projected) job.path_px.emplace_back(p.u, p.v);
  job.labels = std::make_shared<const labeling::LabelResult>(std::move(label.labels));
  job.row = row;
  return job;
}

// Reads every frame, decides its label on this thread and hands the labeled ones to the
// pool; returns the rows of frames.csv. `side_jobs` need no frame: they go to the pool first,
// so that with two or more threads they run beside the frames instead of before or after them.
StatusOr<std::deque<io::FrameRow>> LabelFrames(
    const FrameSetup& f, const io::BagReader& bag,
    const std::vector<std::function<Status()>>& side_jobs, LabelSummary* summary) {
  const LabelOptions& o = f.o;
  std::deque<io::FrameRow> rows;
  Progress progress(o.progress, f.s.path.front().t_s, f.s.path.back().t_s);
  std::atomic<int> already_done{0};
  JobTimes job_times;
  LabelStageTimes& times = summary->stages;
  times.pool_threads = f.threads;
  const auto loop_start = Clock::now();
  double in_visitor_s = 0.0;  // the reading thread's time outside the bag reader
  JobPool pool(f.threads);
  Status read;
  for (const auto& job : side_jobs) {
    if (read.ok()) read = pool.Submit(job);
  }
  const auto read_start = Clock::now();
  times.frame_wait_s += std::chrono::duration<double>(read_start - loop_start).count();
  auto submit = [&](FrameJob job) {
    return pool.Submit([&f, &already_done, &job_times, job = std::move(job)]() {
      return WriteFrameFiles(f, job, &already_done, &job_times);
    });
  };
  // Depth fusion (issue 20): every frame read enters the window with its depth and camera
  // pose; a labeled frame's job waits until `frames_after` more frames are read (or the bag
  // ends), then takes the window's other frames' depth, moved into its camera.
  const std::optional<P2PSettings::Fusion>& fusion = f.p2p ? f.p2p->fusion : std::nullopt;
  struct WindowFrame {
    cv::Mat depth;  // empty: not usable (no depth, or no pose)
    Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  };
  std::deque<WindowFrame> window;  // window[i] is frame number window_first + i (0-based)
  int window_first = 0;
  struct PendingJob {
    int number;  // 0-based frame number (summary->frames - 1 when it was read)
    FrameJob job;
  };
  std::deque<PendingJob> pending;
  const Eigen::Isometry3d robot_from_cam = f.s.rig.cam_from_robot.inverse();
  auto enter_window = [&](const io::ImageFrame& frame, const io::ImageFrame* depth, int start) {
    WindowFrame w;
    if (depth != nullptr && start >= 0 && depth->image.type() == CV_32FC1 &&
        depth->image.size() == cv::Size(f.camera.camera.width, f.camera.camera.height)) {
      w.depth = depth->image;
      w.world_from_cam = WorldFromRobotAt(f.s.path, start, frame.stamp_s + f.sync.time_offset_s,
                                          f.sync.mode == trajectory::SyncMode::kStamp) *
                         robot_from_cam;
    }
    window.push_back(std::move(w));
  };
  // Submits the pending jobs whose window is complete (all of them with `all`), then drops the
  // window frames no pending or later job needs.
  auto submit_ready = [&](bool all) -> Status {
    const int last = window_first + static_cast<int>(window.size()) - 1;
    while (!pending.empty() && (all || pending.front().number + fusion->frames_after <= last)) {
      PendingJob p = std::move(pending.front());
      pending.pop_front();
      const WindowFrame& self = window[p.number - window_first];
      const Eigen::Isometry3d cam_from_world = self.world_from_cam.inverse();
      if (!self.depth.empty()) {
        const int lo = std::max(window_first, p.number - fusion->frames_before);
        const int hi = std::min(last, p.number + fusion->frames_after);
        for (int j = lo; j <= hi; ++j) {
          const WindowFrame& w = window[j - window_first];
          if (j == p.number || w.depth.empty() || (j - p.number) % fusion->frame_step != 0) {
            continue;
          }
          p.job.views.push_back({w.depth, cam_from_world * w.world_from_cam});
        }
      }
      ROUGHLABEL_RETURN_IF_ERROR(submit(std::move(p.job)));
    }
    const int keep_from =
        (pending.empty() ? last + 1 : pending.front().number) - fusion->frames_before;
    while (!window.empty() && window_first < keep_from) {
      window.pop_front();
      ++window_first;
    }
    return Status::Ok();
  };
  // `width` x `height`: the colour frame's size (its pixels may be absent: frames folder).
  auto decide_frame = [&](const io::ImageFrame& frame, int width, int height,
                          const io::ImageFrame* depth) -> Status {
    if (o.max_frames > 0 && summary->frames >= o.max_frames) return Status::Ok();
    Laps laps;
    // Only --p2p needs depth registered to the image; the occlusion check skips other sizes.
    ROUGHLABEL_RETURN_IF_ERROR(
        CheckFrameSizes(f, frame.index, width, height, f.p2p ? depth : nullptr));
    if (summary->frames == 0) summary->first_frame_stamp_s = frame.stamp_s;
    summary->last_frame_stamp_s = frame.stamp_s;
    ++summary->frames;
    rows.emplace_back();
    labeling::FrameLabel label = DecideFrame(f, frame, &rows.back());
    if (fusion) enter_window(frame, depth, static_cast<int>(rows.back().start_index));
    if (label.labeled() && f.occlusion) CheckOcclusion(f, depth, &label, &rows.back(), summary);
    if (!label.labeled()) {
      ++summary->reasons[label.reason];
      progress.Update(summary->frames, frame.stamp_s);
      times.frame_label_s += laps.Lap();
      if (fusion) return submit_ready(false);
      return Status::Ok();
    }
    ++summary->frames_labeled;
    FrameJob job = MakeFrameJob(frame, depth, std::move(label), &rows.back());
    if (f.frames && job.image.empty()) {
      job.image_path = io::FramesImagePath(f.frames->frames_dir, frame.index);
    }
    progress.Update(summary->frames, frame.stamp_s);
    times.frame_label_s += laps.Lap();
    if (fusion) {
      // Waits for the frames after it; submitted by SubmitReady.
      pending.push_back({summary->frames - 1, std::move(job)});
      Status submitted = submit_ready(false);
      times.frame_wait_s += laps.Lap();
      return submitted;
    }
    Status submitted = submit(std::move(job));
    times.frame_wait_s += laps.Lap();
    return submitted;
  };
  auto label_frame = [&](const io::ImageFrame& frame, int width, int height,
                         const io::ImageFrame* depth) -> Status {
    const auto t0 = Clock::now();
    Status status = decide_frame(frame, width, height, depth);
    in_visitor_s += SecondsSince(t0);
    return status;
  };
  if (!read.ok()) {
    // A side job failed (with one thread): no frame is read.
  } else if (f.frames && !f.p2p && !f.occlusion) {
    // IMU labels from the frames folder's index: no image is decoded.
    io::ImageFrame frame;
    for (const io::FramesIndexRow& r : f.frames->rows) {
      frame.index = static_cast<int>(r.index);
      frame.stamp_s = r.stamp_s;
      read = label_frame(frame, r.width_px, r.height_px, nullptr);
      if (!read.ok()) break;
    }
    summary->image_stamps = f.frames->image_stamps;
  } else {
    const std::string depth_topic = f.p2p || f.occlusion ? f.s.rig.topics.depth : "";
    read = ForEachFrameWithDepth(
        bag, f.s.rig.topics.image, depth_topic, f.p2p ? f.stereo : std::nullopt, f.rectifier,
        [&](const io::ImageFrame& frame, const io::ImageFrame* depth) {
          return label_frame(frame, frame.image.cols, frame.image.rows, depth);
        },
        0.02, &summary->image_stamps);
  }
  if (read.ok() && fusion) read = submit_ready(true);  // the last frames' windows end here
  const double read_loop_s = SecondsSince(read_start);
  const auto finish_start = Clock::now();
  const Status written = pool.Finish();
  times.frame_wait_s += SecondsSince(finish_start);
  times.frame_read_s = read_loop_s - in_visitor_s;
  times.frames_s = SecondsSince(loop_start);
  times.job_images_s = job_times.images.seconds();
  times.job_overlay_s = job_times.overlay.seconds();
  times.job_p2p_s = job_times.p2p.seconds();
  ROUGHLABEL_RETURN_IF_ERROR(read);
  ROUGHLABEL_RETURN_IF_ERROR(written);
  summary->frames_already_done = already_done.load();
  return rows;
}

std::string Seconds(double t) {
  std::ostringstream s;
  s.precision(12);
  s << t;
  return s.str();
}

// Refuses a run that labeled fewer than min_labeled_fraction of its frames, with the reasons'
// counts and, when the camera stamps miss the path, both time ranges.
Status CheckLabeledFraction(const FrameSetup& f, const LabelSummary& summary) {
  if (summary.frames == 0 || summary.frames_labeled >= f.o.min_labeled_fraction * summary.frames) {
    return Status::Ok();
  }
  std::string reasons;
  for (const auto& [reason, count] : summary.reasons) {
    reasons += (reasons.empty() ? "" : ", ") + std::to_string(count) + " " + reason;
  }
  std::string m = "labeled only " + std::to_string(summary.frames_labeled) + " of " +
                  std::to_string(summary.frames) + " frames (" + reasons + ")";
  const double offset = f.sync.time_offset_s;
  const double cam0 = summary.first_frame_stamp_s + offset;
  const double cam1 = summary.last_frame_stamp_s + offset;
  const double path0 = f.s.path.front().t_s, path1 = f.s.path.back().t_s;
  if (f.sync.mode == trajectory::SyncMode::kStamp && (cam1 < path0 || cam0 > path1)) {
    m += ": the camera stamps " + Seconds(summary.first_frame_stamp_s) + ".." +
         Seconds(summary.last_frame_stamp_s) + " s (+ time offset " + Seconds(offset) +
         " s) do not overlap the IMU stamps " + Seconds(path0) + ".." + Seconds(path1) +
         " s; are the camera and the IMU on the same clock (check time_offset_s)?";
  } else {
    m += "; see frames.csv for each frame's reason (the sync, time offset, rig extrinsics or "
         "--min_speed_mps may be wrong for this bag)";
  }
  return Status::Error(m);
}

// Refuses camera stamps that do not advance (e.g. every image stamped alike): each such frame
// would be synchronised to the same path sample. The IMU's limit (streams options) applies.
Status CheckCameraStamps(const FrameSetup& f, const LabelSummary& summary) {
  const StampStats& st = summary.image_stamps;
  if (st.count < 2 || st.duplicates <= f.o.streams.max_duplicate_fraction * (st.count - 1)) {
    return Status::Ok();
  }
  return Status::Error("camera topic " + f.s.rig.topics.image + " in " + f.o.bag_path + " has " +
                       std::to_string(st.duplicates) + " of " + std::to_string(st.count) +
                       " image stamps equal to the one before (more than " +
                       Seconds(100.0 * f.o.streams.max_duplicate_fraction) +
                       " %): the frames cannot be placed on the path; check that the camera "
                       "driver stamps each image");
}

// Everything after PrepareOutFolder: signals, frames, frames.csv, the finished manifest.
Status WriteOutputs(const LabelOptions& o, const OutFolderPlan& folder, const Session& s,
                    const std::optional<FrameSetup>& frames, const io::BagReader& bag,
                    LabelSummary* summary) {
  const io::LabelLayout out(o.out_dir);
  LabelStageTimes& times = summary->stages;
  // The signal files and plots and the bag's checksum (a full read of it, ~1 s for 0.8 GB)
  // need no frame: with a pool of two or more threads they run beside the frames (issue 19:
  // serial they were ~21 % of a default session's two-thread run). Either way they are done, each
  // on one thread, before the manifest is written: the same bytes.
  std::vector<std::function<Status()>> side_jobs;
  side_jobs.push_back([&] {
    const auto t0 = Clock::now();
    Status written = WriteSignalOutputs(o, out, s);
    times.signal_outputs_s = SecondsSince(t0);
    return written;
  });
  // The checksum an extraction recorded for this bag (same size and sampled fingerprint) saves
  // a relabel the full read of the bag.
  StatusOr<std::pair<std::string, std::string>> checksum = Status::Error("not computed");
  if (frames && frames->frames) {
    checksum = std::make_pair(frames->frames->bag_checksum_method, frames->frames->bag_checksum);
  } else {
    side_jobs.push_back([&] {
      const auto t0 = Clock::now();
      checksum = BagChecksum(o.bag_path);  // an error leaves it out of the manifest
      times.checksum_s = SecondsSince(t0);
      return Status::Ok();
    });
  }
  if (frames) {
    ROUGHLABEL_RETURN_IF_ERROR(MakeFrameDirs(*frames));
    ROUGHLABEL_ASSIGN_OR_RETURN(const std::deque<io::FrameRow> rows,
                                LabelFrames(*frames, bag, side_jobs, summary));
    Laps laps;
    ROUGHLABEL_RETURN_IF_ERROR(
        io::WriteFramesCsv(out, std::vector<io::FrameRow>(rows.begin(), rows.end()), o.p2p));
    ROUGHLABEL_RETURN_IF_ERROR(CheckCameraStamps(*frames, *summary));
    ROUGHLABEL_RETURN_IF_ERROR(CheckLabeledFraction(*frames, *summary));
    times.finish_s = laps.Lap();
  } else {
    for (const auto& job : side_jobs) ROUGHLABEL_RETURN_IF_ERROR(job());
  }
  const auto t0 = Clock::now();
  const Status written = io::WriteFileAtomic(
      out.Path(io::kManifestJson), ManifestJson(o, s.rig, *summary, folder.identity, checksum));
  times.finish_s += SecondsSince(t0);
  return written;
}

}  // namespace

StatusOr<LabelSummary> LabelSession(const LabelOptions& o) {
  const auto t0 = Clock::now();
  Laps laps;
  ROUGHLABEL_RETURN_IF_ERROR(CheckOptions(o));
  std::optional<P2PSettings> p2p;
  if (o.p2p) {
    ROUGHLABEL_ASSIGN_OR_RETURN(p2p, ParseP2PSettings(o));
  }

  LabelSummary summary;
  summary.out_dir = o.out_dir;
  Session s;
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto bag, io::BagReader::Open(o.bag_path));
  summary.bag_bytes = bag->size_bytes();
  ROUGHLABEL_RETURN_IF_ERROR(LoadRig(o, &s.rig));
  ROUGHLABEL_ASSIGN_OR_RETURN(const OutFolderPlan folder, PlanOutFolder(o));
  summary.stages.open_s = laps.Lap();
  ROUGHLABEL_RETURN_IF_ERROR(ReadSignals(o, *bag, &s, &summary));
  summary.stages.read_signals_s = laps.Lap();
  ROUGHLABEL_RETURN_IF_ERROR(ComputePath(o, &s, &summary));
  summary.stages.compute_path_s = laps.Lap();
  std::optional<FrameSetup> frames;
  if (!o.no_images) {
    ROUGHLABEL_ASSIGN_OR_RETURN(FrameSetup setup, SetUpFrames(o, *bag, s, p2p, &summary));
    if (!o.frames_dir.empty()) {
      // Writes into frames_dir only (never into out_dir): extracted once, then reused.
      ROUGHLABEL_ASSIGN_OR_RETURN(
          setup.frames, ExtractFrames({o.bag_path, s.rig.topics.image, o.frames_dir, false,
                                       o.threads, o.progress, s.rig.topics.camera_info, s.rig}));
      summary.frames_extracted = setup.frames->frames_written;
      const io::FramesIndexRow& first = setup.frames->rows.front();
      ROUGHLABEL_RETURN_IF_ERROR(CheckFrameSizes(setup, static_cast<int>(first.index),
                                                 first.width_px, first.height_px, nullptr));
    }
    // With a frames folder the bag's images are read only for --p2p and the occlusion check.
    if (!setup.frames || p2p || setup.occlusion) {
      ROUGHLABEL_RETURN_IF_ERROR(ProbeFirstFrame(setup, *bag));
    }
    frames.emplace(std::move(setup));
  }
  // Every input is checked: only now is the folder touched.
  ROUGHLABEL_RETURN_IF_ERROR(PrepareOutFolder(o, folder));
  summary.stages.setup_frames_s = laps.Lap();
  // A failure from here on leaves the incomplete manifest: the next run resumes.
  ROUGHLABEL_RETURN_IF_ERROR(WriteOutputs(o, folder, s, frames, *bag, &summary));
  summary.seconds = SecondsSince(t0);
  return summary;
}

}  // namespace roughlabel::pipeline
