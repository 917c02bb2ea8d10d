#include "roughlabel/pipeline/label_session.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <thread>

#include "label_job_pool.h"
#include "label_outputs.h"
#include "label_p2p.h"
#include "roughlabel/core/version.h"
#include "roughlabel/geometry/camera_projection.h"
#include "roughlabel/io/bag_reader.h"
#include "roughlabel/io/files.h"
#include "roughlabel/io/rig_io.h"
#include "roughlabel/labeling/render.h"

namespace roughlabel::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string FrameName(int index, const char* ext) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06d%s", index, ext);
  return buf;
}

// Writes `image` to `path` unless the file is already there (a rerun). Returns whether it
// was written.
StatusOr<bool> WriteIfMissing(const std::string& path, const cv::Mat& image,
                              const std::vector<int>& params = {}) {
  if (io::FileExists(path)) return false;
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteImageAtomic(path, image, params));
  return true;
}

// Everything computed before the frames are read.
struct Session {
  Rig rig;
  std::vector<ImuSample> imu;
  std::vector<SpeedSample> odom;
  // Aligned with `path`: the IMU samples the path was computed at.
  Path path;
  std::vector<double> a, metric, speed, yaw_rate;
};

Status LoadInputs(const LabelOptions& o, const io::BagReader& bag, Session* s,
                  LabelSummary* summary) {
  // Rig, calibration, topic overrides.
  if (!o.rig_path.empty()) {
    ROUGHLABEL_ASSIGN_OR_RETURN(s->rig, io::LoadRig(o.rig_path));
  } else if (!o.no_images) {
    return Status::Error(
        "--rig is required (a rig YAML, SPEC §2, e.g. configs/rig_sim.yaml); "
        "only --no_images runs without one");
  }
  if (!o.calibration_path.empty()) {
    auto cal = io::LoadRig(o.calibration_path);
    if (!cal.ok()) return cal.status().WithContext("--calibration");
    s->rig.cam_from_robot = cal->cam_from_robot;
    s->rig.imu_from_robot = cal->imu_from_robot;
    s->rig.time_offset_s = cal->time_offset_s;
  }
  RigTopics& t = s->rig.topics;
  if (!o.topic_imu.empty()) t.imu = o.topic_imu;
  if (!o.topic_odom.empty()) t.odom = o.topic_odom;
  if (!o.topic_image.empty()) t.image = o.topic_image;
  if (!o.topic_depth.empty()) t.depth = o.topic_depth;
  if (!o.topic_camera_info.empty()) t.camera_info = o.topic_camera_info;

  // Signals.
  ROUGHLABEL_ASSIGN_OR_RETURN(s->imu, bag.ReadImu(t.imu, &summary->imu_stamps));
  if (s->imu.size() < 2) {
    return Status::Error("IMU topic " + t.imu + " in " + o.bag_path + " has " +
                         std::to_string(s->imu.size()) +
                         " messages; labeling needs at least 2 (check --topic_imu)");
  }
  ROUGHLABEL_ASSIGN_OR_RETURN(s->odom, bag.ReadSpeed(t.odom, &summary->odom_stamps));
  if (s->odom.empty()) {
    return Status::Error("odometry topic " + t.odom + " in " + o.bag_path +
                         " has no messages; the forward speed comes from it (check --topic_odom)");
  }
  summary->imu_samples = static_cast<int>(s->imu.size());
  summary->odom_samples = static_cast<int>(s->odom.size());
  summary->duration_s = s->imu.back().t_s - s->imu.front().t_s;

  const Eigen::Matrix3d robot_from_imu = s->rig.imu_from_robot.linear().transpose();
  std::vector<double> a = imu::VerticalAcceleration(s->imu, robot_from_imu, s->rig.gravity_mps2);
  auto metric = imu::RoughnessMetric(a, o.metric);
  if (!metric.ok()) return metric.status();
  std::vector<double> stamps(s->imu.size());
  for (size_t i = 0; i < s->imu.size(); ++i) stamps[i] = s->imu[i].t_s;
  std::vector<double> yaw = o.yaw_rate_source == YawRateSource::kGyro
                                ? imu::RobotYawRate(s->imu, robot_from_imu)
                                : trajectory::InterpolateYawRate(s->odom, stamps);
  std::vector<double> speed = trajectory::InterpolateSpeed(s->odom, stamps);

  // Path: dead reckoning at the IMU stamps (eq. 4.1), or the given trajectory resampled.
  size_t first = 0;
  if (o.trajectory_path.empty()) {
    ROUGHLABEL_ASSIGN_OR_RETURN(s->path, trajectory::DeadReckon(stamps, speed, yaw));
  } else {
    auto traj = io::ReadTrajectoryCsv(o.trajectory_path);
    if (!traj.ok()) return traj.status().WithContext("--trajectory");
    int first_kept = -1;
    auto path = trajectory::ResampleTrajectory(*traj, stamps, &first_kept);
    if (!path.ok()) return path.status().WithContext("--trajectory " + o.trajectory_path);
    if (path->size() < 2) {
      return Status::Error(
          "--trajectory " + o.trajectory_path + " spans " + std::to_string(traj->front().t_s) +
          ".." + std::to_string(traj->back().t_s) + " s, which does not overlap the IMU stamps " +
          std::to_string(stamps.front()) + ".." + std::to_string(stamps.back()) +
          " s (is it on the same clock?)");
    }
    s->path = std::move(path).value();
    first = static_cast<size_t>(first_kept);
  }
  const size_t n = s->path.size();
  s->a.assign(a.begin() + first, a.begin() + first + n);
  s->metric.assign(metric->begin() + first, metric->begin() + first + n);
  s->speed.assign(speed.begin() + first, speed.begin() + first + n);
  s->yaw_rate.assign(yaw.begin() + first, yaw.begin() + first + n);
  for (size_t i = 1; i < n; ++i) {
    summary->path_length_m +=
        std::hypot(s->path[i].x_m - s->path[i - 1].x_m, s->path[i].y_m - s->path[i - 1].y_m);
  }
  return Status::Ok();
}

Status WriteSignalOutputs(const LabelOptions& o, const Session& s) {
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteTrajectoryCsv(o.out_dir + "/path.csv", s.path));
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(
      o.out_dir + "/metric.csv", MetricCsv(s.path, s.a, s.metric, s.speed, s.yaw_rate, o.classes)));
  if (!o.write_plots) return Status::Ok();
  ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(o.out_dir + "/plots"));
  ROUGHLABEL_RETURN_IF_ERROR(
      io::WriteImageAtomic(o.out_dir + "/plots/imu_signal.png",
                           SignalPlot(s.path, s.a, s.metric, s.speed, o.metric, o.classes)));
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteImageAtomic(
      o.out_dir + "/plots/path.png",
      labeling::RenderPathPlot(s.path, o.trajectory_path.empty()
                                           ? "dead-reckoned path (eq. 4.1), start green, end red"
                                           : "trajectory " + o.trajectory_path)));
  return Status::Ok();
}

// The camera model: P from CameraInfo when the bag has one, else from the rig's camera:.
// `expected` receives the image size the camera model is for (CameraInfo's, else the rig's).
Status ResolveCamera(const LabelOptions& o, const io::BagReader& bag, const Rig& rig,
                     PinholeCamera* camera, cv::Size* expected, std::string* source,
                     LabelSummary* summary) {
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto info, bag.ReadCameraInfo(rig.topics.camera_info));
  *expected =
      info ? cv::Size(info->width, info->height) : cv::Size(rig.camera.width, rig.camera.height);
  *source = info ? "CameraInfo on " + rig.topics.camera_info : "the rig's camera: block";
  if (info && info->P.norm() > 0.0 && info->P(2, 2) != 0.0) {
    *camera = PinholeCamera::FromProjection(info->P, info->width, info->height);
    summary->used_camera_info = true;
    return Status::Ok();
  }
  if (info && info->K.norm() > 0.0) {
    *camera = PinholeCamera{static_cast<int>(info->width),
                            static_cast<int>(info->height),
                            info->K(0, 0),
                            info->K(1, 1),
                            info->K(0, 2),
                            info->K(1, 2)};
    summary->used_camera_info = true;
    return Status::Ok();
  }
  if (!rig.camera.valid()) {
    return Status::Error("no camera model: " + o.bag_path + " has no CameraInfo on " +
                         rig.topics.camera_info +
                         " and the rig's camera: fx, fy are 0 (set "
                         "them in the rig, or --topic_camera_info)");
  }
  *camera = rig.camera;
  camera->width = expected->width;  // the frames are checked against this size
  camera->height = expected->height;
  return Status::Ok();
}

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

}  // namespace

StatusOr<YawRateSource> ParseYawRateSource(const std::string& name) {
  if (name == "gyro") return YawRateSource::kGyro;
  if (name == "odom") return YawRateSource::kOdom;
  return Status::Error("unknown --yaw_rate_source '" + name + "': use gyro or odom");
}

StatusOr<P2PNeighbors> ParseP2PNeighbors(const std::string& name) {
  if (name == "labeled") return P2PNeighbors::kLabeled;
  if (name == "all_valid") return P2PNeighbors::kAllValid;
  return Status::Error("unknown --p2p_neighbors '" + name + "': use labeled or all_valid");
}

StatusOr<LabelSummary> LabelSession(const LabelOptions& o) {
  const auto t0 = Clock::now();
  if (o.bag_path.empty()) return Status::Error("--bag is required (a ROS1 bag)");
  if (o.out_dir.empty()) return Status::Error("--out is required (the output directory)");
  if (o.p2p) ROUGHLABEL_RETURN_IF_ERROR(ValidateP2POptions(o));
  if (o.p2p && o.no_images) return Status::Error("--p2p needs the camera; drop --no_images");
  if (o.labeler.start_width_px < 1 || o.labeler.shrink_px_per_point < 0) {
    return Status::Error("--start_width_px must be >= 1 and --shrink_px_per_point >= 0");
  }
  if (!(o.min_speed_mps >= 0.0)) return Status::Error("--min_speed_mps must be >= 0");
  if (o.overlay_format != "jpg" && o.overlay_format != "png") {
    return Status::Error("--overlay_format must be jpg or png, got '" + o.overlay_format + "'");
  }

  LabelSummary summary;
  summary.out_dir = o.out_dir;
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto bag, io::BagReader::Open(o.bag_path));
  summary.bag_bytes = bag->size_bytes();
  Session s;
  ROUGHLABEL_RETURN_IF_ERROR(LoadInputs(o, *bag, &s, &summary));
  ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(o.out_dir));
  ROUGHLABEL_RETURN_IF_ERROR(WriteSignalOutputs(o, s));

  std::deque<FrameRow> rows;
  if (!o.no_images) {
    PinholeCamera camera;
    cv::Size camera_size;
    std::string camera_source;
    ROUGHLABEL_RETURN_IF_ERROR(
        ResolveCamera(o, *bag, s.rig, &camera, &camera_size, &camera_source, &summary));
    const bool categorical = o.classes != imu::ImuClasses::kContinuous;
    std::vector<std::string> dirs = {"images", "labels_imu_value", "velocity_mask"};
    if (categorical) dirs.push_back("labels_imu");
    if (o.write_overlays) dirs.push_back("overlays");
    if (o.p2p) {
      dirs.push_back("labels_p2p");
      dirs.push_back("p2p_distance");
    }
    for (const auto& d : dirs) ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(o.out_dir + "/" + d));

    trajectory::SyncOptions sync = o.sync;
    sync.time_offset_s = o.time_offset_override_s.value_or(s.rig.time_offset_s);
    labeling::ProjectionOptions projection = o.projection;
    projection.path_height_m = s.rig.path_height_m;
    labeling::LabelerOptions labeler = o.labeler;
    labeler.classes = o.classes;
    const int no_info = categorical ? imu::NumClasses(o.classes) : 255;
    Progress progress(o.progress, s.path.front().t_s, s.path.back().t_s);
    const std::string out = o.out_dir + "/";
    const std::string depth_topic = o.p2p ? s.rig.topics.depth : "";
    const int threads =
        o.threads > 0 ? o.threads : std::max(1u, std::thread::hardware_concurrency());
    LabelOptions p2p_options = o;
    if (threads > 1) p2p_options.threads = 1;  // the pool already runs frames in parallel
    std::atomic<int> already_done{0};
    JobPool pool(threads);

    auto visit = [&](const io::ImageFrame& frame, const io::ImageFrame* depth) -> Status {
      if (o.max_frames > 0 && summary.frames >= o.max_frames) return Status::Ok();
      // A size mismatch means the wrong topic or camera model: every label would be off.
      if (frame.image.size() != camera_size) {
        return Status::Error(
            "image " + std::to_string(frame.index) + " on " + s.rig.topics.image + " is " +
            std::to_string(frame.image.cols) + "x" + std::to_string(frame.image.rows) + " but " +
            camera_source + " says " + std::to_string(camera_size.width) + "x" +
            std::to_string(camera_size.height) + "; check the topics in the rig file");
      }
      if (depth != nullptr && depth->image.size() != frame.image.size()) {
        return Status::Error(
            "depth image on " + s.rig.topics.depth + " at stamp " + std::to_string(depth->stamp_s) +
            " is " + std::to_string(depth->image.cols) + "x" + std::to_string(depth->image.rows) +
            ", the colour image is " + std::to_string(frame.image.cols) + "x" +
            std::to_string(frame.image.rows) +
            "; roughlabel needs depth registered to the colour camera");
      }
      ++summary.frames;
      FrameRow row;
      row.index = frame.index;
      row.stamp_s = frame.stamp_s;
      row.corrected_stamp_s = frame.stamp_s + sync.time_offset_s;
      const int start = trajectory::StartIndex(s.path, frame.index, frame.stamp_s, sync);
      row.start_index = start;
      const int W = frame.image.cols, H = frame.image.rows;
      std::vector<labeling::ProjectedPathPoint> projected;
      labeling::LabelResult labels;
      if (start < 0) {
        row.reason = "no_imu";
      } else {
        projected = labeling::ProjectPath(s.path, start, s.rig.cam_from_robot, camera, projection);
        if (projected.empty()) {
          row.reason = s.speed[start] < o.min_speed_mps ? "robot_stopped" : "path_not_in_view";
        }
      }
      if (row.reason.empty()) {
        std::vector<labeling::LabelPoint> points;
        points.reserve(projected.size());
        for (const auto& p : projected) points.push_back({p.u, p.v, s.metric[p.path_index]});
        labeler.width = W;
        labeler.height = H;
        labels = labeling::LabelRows(points, labeler);
        double speed_sum = 0.0;
        for (int i : labels.used_points) speed_sum += s.speed[projected[i].path_index];
        row.mean_speed_mps =
            labels.used_points.empty() ? 0.0 : speed_sum / labels.used_points.size();
        row.labeled_pixels = labels.labeled_pixels;
        if (labels.labeled_pixels == 0) {
          row.reason = "path_above_label_rows";
        } else if (row.mean_speed_mps < o.min_speed_mps) {
          row.reason = "robot_stopped";
        }
      }
      if (!row.reason.empty()) {
        ++summary.reasons[row.reason];
        rows.push_back(row);
        progress.Update(summary.frames, frame.stamp_s);
        return Status::Ok();
      }
      // Labeled: encode and write what is not there yet (in the pool: the expensive part).
      ++summary.frames_labeled;
      rows.push_back(row);
      FrameRow* row_ptr = &rows.back();  // std::deque: stable while more rows are added
      auto shared = std::make_shared<labeling::LabelResult>(std::move(labels));
      std::vector<cv::Point2d> path_px;
      path_px.reserve(projected.size());
      for (const auto& p : projected) path_px.emplace_back(p.u, p.v);
      cv::Mat depth_image = depth != nullptr ? depth->image : cv::Mat();
      const bool have_depth = depth != nullptr;
      auto job = [&, row_ptr, shared, path_px = std::move(path_px), depth_image, have_depth,
                  image = frame.image, index = frame.index]() -> Status {
        int written = 0;
        auto target = [&](const std::string& dir, const std::string& ext) {
          return out + dir + "/" + FrameName(index, ext.c_str());
        };
        auto put = [&](const std::string& dir, const std::string& ext, const cv::Mat& img,
                       const std::vector<int>& params = {}) -> Status {
          ROUGHLABEL_ASSIGN_OR_RETURN(const bool w, WriteIfMissing(target(dir, ext), img, params));
          written += w ? 1 : 0;
          return Status::Ok();
        };
        auto put_float = [&](const std::string& dir, const cv::Mat& img) -> Status {
          const std::string path = target(dir, ".tiff");
          if (io::FileExists(path)) return Status::Ok();
          ROUGHLABEL_RETURN_IF_ERROR(io::WriteImageAtomic(path, img));
          ++written;
          return Status::Ok();
        };
        // zlib level 1: ~30 % faster than the default 3 for ~4 % more bytes.
        ROUGHLABEL_RETURN_IF_ERROR(put("images", ".png", image, {cv::IMWRITE_PNG_COMPRESSION, 1}));
        if (categorical) ROUGHLABEL_RETURN_IF_ERROR(put("labels_imu", ".png", shared->classes));
        ROUGHLABEL_RETURN_IF_ERROR(put_float("labels_imu_value", shared->metric));
        ROUGHLABEL_RETURN_IF_ERROR(put_float(
            "velocity_mask", labeling::VelocityMask(shared->metric, row_ptr->mean_speed_mps)));
        const std::string overlay_ext = "." + o.overlay_format;
        if (o.write_overlays && !io::FileExists(target("overlays", overlay_ext))) {
          ROUGHLABEL_RETURN_IF_ERROR(
              put("overlays", overlay_ext,
                  labeling::RenderOverlay(image, shared->metric, o.classes, path_px)));
        }
        if (o.p2p) {
          if (!have_depth || depth_image.size() != image.size()) {
            row_ptr->p2p_note = !have_depth ? "no_depth" : "depth_size_mismatch";
          } else if (!io::FileExists(target("labels_p2p", ".png")) ||
                     !io::FileExists(target("p2p_distance", ".tiff"))) {
            const cv::Mat mask = shared->metric == shared->metric;  // not NaN -> 255
            auto p2p =
                ComputeP2PLabels(depth_image, camera, mask, categorical ? no_info : 4, p2p_options);
            if (!p2p.ok()) {
              return p2p.status().WithContext("frame " + std::to_string(index) +
                                              " (point-to-plane)");
            }
            row_ptr->p2p_pixels = p2p->valued_pixels;
            ROUGHLABEL_RETURN_IF_ERROR(put("labels_p2p", ".png", p2p->classes));
            ROUGHLABEL_RETURN_IF_ERROR(put_float("p2p_distance", p2p->distance_m));
          } else {
            row_ptr->p2p_pixels = -2;  // already done: count unknown without recomputing
          }
        }
        if (written == 0) ++already_done;
        return Status::Ok();
      };
      progress.Update(summary.frames, frame.stamp_s);
      return pool.Submit(std::move(job));
    };
    const Status read =
        bag->ForEachFrame(s.rig.topics.image, depth_topic, visit, 0.02, &summary.image_stamps);
    const Status written = pool.Finish();
    ROUGHLABEL_RETURN_IF_ERROR(read);
    ROUGHLABEL_RETURN_IF_ERROR(written);
    summary.frames_already_done = already_done.load();
    ROUGHLABEL_RETURN_IF_ERROR(
        io::WriteFileAtomic(o.out_dir + "/frames.csv", FramesCsv(rows, o.p2p)));
  }
  ROUGHLABEL_RETURN_IF_ERROR(
      io::WriteFileAtomic(o.out_dir + "/manifest.json", ManifestJson(o, s.rig, summary)));
  summary.seconds = SecondsSince(t0);
  return summary;
}

std::string FormatLabelSummary(const LabelSummary& s) {
  std::ostringstream out;
  out.precision(3);
  out << "IMU " << s.imu_samples << " samples over " << s.duration_s << " s, path "
      << s.path_length_m << " m";
  if (s.frames > 0) {
    out << "; labeled " << s.frames_labeled << " of " << s.frames << " frames";
    if (!s.reasons.empty()) {
      out << " (";
      bool first = true;
      for (const auto& [reason, count] : s.reasons) {
        out << (first ? "" : ", ") << count << " " << reason;
        first = false;
      }
      out << ")";
    }
    if (s.frames_already_done > 0) out << ", " << s.frames_already_done << " already done";
  }
  out << " in " << s.seconds << " s -> " << s.out_dir;
  return out.str();
}

}  // namespace roughlabel::pipeline
