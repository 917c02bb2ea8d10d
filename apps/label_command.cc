// `roughlabel label`: flags -> pipeline::LabelOptions -> pipeline::LabelSession (SPEC §10).
#include <gflags/gflags.h>

#include <cmath>
#include <iostream>

#include "commands.h"
#include "flags.h"
#include "roughlabel/pipeline/label_session.h"

DEFINE_string(calibration, "",
              "Calibration YAML (rig keys): its cam_from_robot, imu_from_robot and "
              "time_offset_s replace the rig's.");
DEFINE_string(trajectory, "", "Trajectory CSV t,x,y,theta replacing dead reckoning (SPEC §4).");
DEFINE_bool(no_images, false,
            "IMU only: write metric.csv, path.csv and plots, read no camera (SPEC §3-4).");
DEFINE_string(imu_filter, "mean_smooth", "sma_raw | sma_energy | mean_smooth | gaussian_smooth.");
DEFINE_int32(imu_window, 0,
             "Filter window in samples; 0 = the filter's default (100 sma_raw, 50 otherwise).");
DEFINE_double(imu_gaussian_sigma, 0.0, "gaussian_smooth sigma in samples; 0 = window / 5.");
DEFINE_string(imu_classes, "coarse", "coarse (Table 3.1) | fine (0-35) | continuous.");
DEFINE_string(yaw_rate_source, "gyro", "Yaw rate for dead reckoning: gyro | odom.");
DEFINE_string(sync, "stamp",
              "stamp: startIndex = first path sample at t_cam + time_offset_s; index: the "
              "thesis's round(k / f_cam * f_imu) (eq. 4.2-4.3).");
DEFINE_string(time_offset_override_s, "",
              "Camera-IMU offset (t_imu = t_cam + offset) replacing the rig's; empty = rig.");
DEFINE_double(sync_camera_rate_hz, 10.0, "Nominal camera rate for --sync=index.");
DEFINE_double(sync_imu_rate_hz, 200.0, "Nominal IMU rate for --sync=index.");
DEFINE_double(max_sync_gap_s, 0.1,
              "A frame farther than this from every IMU sample gets no label (no_imu).");
DEFINE_string(path_clip, "first_exit", "first_exit | thesis (keep every in-image point).");
DEFINE_double(max_lookahead_s, 30.0, "Project path samples up to this far ahead (0 = all).");
DEFINE_int32(start_width_px, 725, "Width of the first labeled row (SPEC §6).");
DEFINE_int32(shrink_px_per_point, 1, "Half-width decrease per path point (SPEC §6).");
DEFINE_int32(max_label_rows, 300, "Keep labels only in the bottom N rows (0 = all).");
DEFINE_bool(fill_gaps, true, "Interpolate unlabeled rows between labeled ones (SPEC §6).");
DEFINE_double(min_speed_mps, 0.3, "Mean speed below which a frame is 'robot_stopped'.");
DEFINE_bool(overlays, true, "Write overlays/NNNNNN.<overlay_format>.");
DEFINE_string(overlay_format, "jpg", "Overlay encoding: jpg | png.");
DEFINE_bool(plots, true, "Write plots/imu_signal.png and plots/path.png.");
DEFINE_int32(max_frames, 0, "Label at most this many frames (0 = all).");
DEFINE_bool(progress, true, "Progress on stderr (frames, frames/s, ETA).");
DEFINE_bool(p2p, false, "Also write point-to-plane labels on the IMU mask (SPEC §7).");
DEFINE_double(p2p_radius_m, 0.2, "Point-to-plane kernel radius (m).");
DEFINE_string(p2p_mode, "abs", "abs (eq. 3.9) | max (eq. 3.10) | mean (eq. 3.11).");
DEFINE_bool(p2p_include_query, false, "Include the query point in its neighbourhood (eq. 3.6).");
DEFINE_string(p2p_neighbors, "labeled", "labeled (thesis) | all_valid depth pixels.");

namespace roughlabel::apps {
namespace {

// The flags of this command and the shared ones, for the manifest.
std::map<std::string, std::string> ManifestFlags() {
  std::map<std::string, std::string> out;
  std::vector<gflags::CommandLineFlagInfo> all;
  gflags::GetAllFlags(&all);
  for (const auto& f : all) {
    if (f.filename.find("label_command.cc") != std::string::npos ||
        f.filename.find("apps/flags.cc") != std::string::npos) {
      out[f.name] = f.current_value;
    }
  }
  return out;
}

}  // namespace

int RunLabel(const Args& args) {
  const std::string cmd = "label";
  if (!args.empty()) {
    return Fail(cmd, "unexpected argument '" + args[0] + "' (use --bag B --rig R --out DIR)");
  }
  pipeline::LabelOptions o;
  o.bag_path = FLAGS_bag;
  o.rig_path = FLAGS_rig;
  o.calibration_path = FLAGS_calibration;
  o.trajectory_path = FLAGS_trajectory;
  o.out_dir = FLAGS_out;
  o.topics_override = {FLAGS_topic_imu, FLAGS_topic_odom, FLAGS_topic_image, FLAGS_topic_depth,
                       FLAGS_topic_camera_info};
  auto filter = imu::ParseImuFilter(FLAGS_imu_filter);
  if (!filter.ok()) return Fail(cmd, filter.status().message());
  o.metric.filter = *filter;
  o.metric.window_samples = FLAGS_imu_window;
  o.metric.gaussian_sigma_samples = FLAGS_imu_gaussian_sigma;
  auto classes = imu::ParseImuClasses(FLAGS_imu_classes);
  if (!classes.ok()) return Fail(cmd, classes.status().message());
  o.classes = *classes;
  auto yaw = pipeline::ParseYawRateSource(FLAGS_yaw_rate_source);
  if (!yaw.ok()) return Fail(cmd, yaw.status().message());
  o.yaw_rate_source = *yaw;
  auto sync = trajectory::ParseSyncMode(FLAGS_sync);
  if (!sync.ok()) return Fail(cmd, sync.status().message());
  o.sync.mode = *sync;
  o.sync.camera_rate_hz = FLAGS_sync_camera_rate_hz;
  o.sync.imu_rate_hz = FLAGS_sync_imu_rate_hz;
  o.sync.max_gap_s = FLAGS_max_sync_gap_s;
  if (!FLAGS_time_offset_override_s.empty()) {
    char* end = nullptr;
    const double v = std::strtod(FLAGS_time_offset_override_s.c_str(), &end);
    if (end == FLAGS_time_offset_override_s.c_str() || *end != '\0' || !std::isfinite(v)) {
      return Fail(cmd, "--time_offset_override_s '" + FLAGS_time_offset_override_s +
                           "' is not a number of seconds");
    }
    o.time_offset_override_s = v;
  }
  auto clip = labeling::ParsePathClip(FLAGS_path_clip);
  if (!clip.ok()) return Fail(cmd, clip.status().message());
  o.projection.clip = *clip;
  o.projection.max_lookahead_s = FLAGS_max_lookahead_s;
  o.labeler.start_width_px = FLAGS_start_width_px;
  o.labeler.shrink_px_per_point = FLAGS_shrink_px_per_point;
  o.labeler.max_label_rows = FLAGS_max_label_rows;
  o.labeler.fill_gaps = FLAGS_fill_gaps;
  o.min_speed_mps = FLAGS_min_speed_mps;
  o.no_images = FLAGS_no_images;
  o.write_overlays = FLAGS_overlays;
  o.overlay_format = FLAGS_overlay_format;
  o.write_plots = FLAGS_plots;
  o.max_frames = FLAGS_max_frames;
  o.progress = FLAGS_progress;
  o.p2p = FLAGS_p2p;
  o.p2p_radius_m = FLAGS_p2p_radius_m;
  o.p2p_mode = FLAGS_p2p_mode;
  o.p2p_include_query = FLAGS_p2p_include_query;
  auto neighbours = pipeline::ParseP2PNeighbors(FLAGS_p2p_neighbors);
  if (!neighbours.ok()) return Fail(cmd, neighbours.status().message());
  o.p2p_neighbors = *neighbours;
  o.threads = FLAGS_threads;
  o.flags = ManifestFlags();
  o.command_line = "roughlabel label";
  for (const auto& [name, value] : o.flags) {
    gflags::CommandLineFlagInfo info;
    if (gflags::GetCommandLineFlagInfo(name.c_str(), &info) && !info.is_default) {
      o.command_line += " --" + name + "=" + value;
    }
  }
  auto summary = pipeline::LabelSession(o);
  if (!summary.ok()) return Fail(cmd, summary.status().message());
  std::cout << pipeline::FormatLabelSummary(*summary) << "\n";
  return 0;
}

}  // namespace roughlabel::apps
