// `roughlabel label`: flags -> pipeline::LabelOptions -> pipeline::LabelSession (SPEC §10).
// Every default is LabelOptions' (option_flags.h).
#include <gflags/gflags.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#include "command_options.h"
#include "commands.h"
#include "flags.h"
#include "option_flags.h"
#include "roughlabel/pipeline/label_session.h"

namespace {
const roughlabel::pipeline::LabelOptions kDefaults;
// A flag default as people write it: 1, 30, 0.8.
std::string ShortNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}
}  // namespace

// (gflags type, flag, LabelOptions field, help)
#define LABEL_FLAGS(X)                                                                            \
  X(string, calibration, calibration_path,                                                        \
    "Calibration YAML (rig keys): its cam_from_robot, imu_from_robot and time_offset_s replace "  \
    "the rig's.")                                                                                 \
  X(string, trajectory, trajectory_path,                                                          \
    "Trajectory CSV t,x,y,theta replacing dead reckoning (SPEC §4).")                             \
  X(bool, no_images, no_images,                                                                   \
    "IMU only: write metric.csv, path.csv and plots, read no camera (SPEC §3-4).")                \
  X(string, frames, frames_dir,                                                                   \
    "Extracted frames folder shared by every relabel of the bag: made on first use; images/ "     \
    "then links to it and IMU labels decode no image.")                                           \
  X(int32, imu_window, metric.window_samples,                                                     \
    "Filter window in samples; 0 = the filter's default (100 sma_raw, 50 otherwise).")            \
  X(double, imu_gaussian_sigma, metric.gaussian_sigma_samples,                                    \
    "gaussian_smooth sigma in samples; 0 = window / 5.")                                          \
  X(bool, imu_speed_normalize, speed_normalization.enabled,                                       \
    "Metric times (v_ref / max(v, v_min))^k (issue 17; --imu_speed_exponent).")                   \
  X(double, imu_speed_min_mps, speed_normalization.min_speed_mps,                                 \
    "--imu_speed_normalize: v_min (m/s); slower samples use it and are not fitted.")              \
  X(double, imu_speed_reference_mps, speed_normalization.reference_speed_mps,                     \
    "--imu_speed_normalize: v_ref (m/s), the speed whose metric the classes apply to.")           \
  X(double, sync_camera_rate_hz, sync.camera_rate_hz, "Nominal camera rate for --sync=index.")    \
  X(double, sync_imu_rate_hz, sync.imu_rate_hz, "Nominal IMU rate for --sync=index.")             \
  X(double, max_sync_gap_s, sync.max_gap_s,                                                       \
    "A frame farther than this from every IMU sample gets no label (no_imu).")                    \
  X(double, max_lookahead_s, projection.max_lookahead_s,                                          \
    "Project path samples up to this far ahead (0 = all).")                                       \
  X(int32, start_width_px, labeler.start_width_px, "Width of the first labeled row (SPEC §6).")   \
  X(int32, shrink_px_per_point, labeler.shrink_px_per_point,                                      \
    "Half-width decrease per path point (SPEC §6).")                                              \
  X(int32, max_label_rows, labeler.max_label_rows,                                                \
    "Keep labels only in the bottom N rows (0 = all).")                                           \
  X(bool, fill_gaps, labeler.fill_gaps,                                                           \
    "Interpolate unlabeled rows between labeled ones (SPEC §6).")                                 \
  X(double, min_speed_mps, min_speed_mps, "Mean speed below which a frame is 'robot_stopped'.")   \
  X(double, max_stamp_gap_s, streams.max_gap_s,                                                   \
    "Refuse an IMU or odometry stamp gap longer than this (s); split the bag there instead.")     \
  X(double, max_non_finite_fraction, streams.max_non_finite_fraction,                             \
    "Refuse a stream with more than this fraction of NaN/inf samples (fewer are dropped).")       \
  X(double, max_imu_tilt_deg, imu_mounting.max_angle_deg,                                         \
    "Refuse when the IMU's mean specific force is further than this from robot +z (deg).")        \
  X(double, min_labeled_fraction, min_labeled_fraction,                                           \
    "Fail when fewer than this fraction of the frames get a label.")                              \
  X(bool, overlays, write_overlays, "Write overlays/NNNNNN.<overlay_format>.")                    \
  X(string, overlay_format, overlay_format, "Overlay encoding: jpg | png.")                       \
  X(bool, plots, write_plots, "Write plots/imu_signal.png and plots/path.png.")                   \
  X(bool, write_label_time, write_label_time,                                                     \
    "Write labels_time/NNNNNN.tiff: when each labeled pixel's path point was driven (s after "    \
    "the frame's corrected stamp); evaluate's felt precision uses it.")                           \
  X(int32, max_frames, max_frames, "Label at most this many frames (0 = all).")                   \
  X(bool, progress, progress, "Progress on stderr (frames, frames/s, ETA).")                      \
  X(bool, occlusion_check, occlusion_check,                                                       \
    "Where the bag has depth, clear labeled pixels whose depth is shorter than the painting "     \
    "path point's camera z by more than the tolerance (issue 20); false = the thesis's labels.")  \
  X(double, occlusion_tolerance_m, occlusion.min_tolerance_m,                                     \
    "Occlusion check: smallest depth deficit (m) that counts as occluded.")                       \
  X(double, occlusion_tolerance_per_m2, occlusion.tolerance_per_m2,                               \
    "Occlusion check: tolerance grows as this * z^2 (1/m; stereo noise, 3 sigma of the sim's).")  \
  X(double, occlusion_tolerance_fraction, occlusion.tolerance_fraction,                           \
    "Occlusion check: tolerance at least this fraction of z (the flat-ground model's error).")    \
  X(bool, p2p, p2p, "Also write point-to-plane labels on the IMU mask (SPEC §7).")                \
  X(double, p2p_radius_m, p2p_radius_m, "Point-to-plane kernel radius (m).")                      \
  X(string, p2p_mode, p2p_mode, "abs (eq. 3.9) | max (eq. 3.10) | mean (eq. 3.11).")              \
  X(bool, p2p_include_query, p2p_include_query,                                                   \
    "Include the query point in its neighbourhood (eq. 3.6).")                                    \
  X(int32, p2p_fusion_frames_after, p2p_fusion_frames_after,                                      \
    "Depth fusion: fuse the depth of this many later frames into each frame's (issue 20).")       \
  X(int32, p2p_fusion_frames_before, p2p_fusion_frames_before,                                    \
    "Depth fusion: and of this many earlier frames.")                                             \
  X(int32, p2p_fusion_frame_step, p2p_fusion_frame_step,                                          \
    "Depth fusion: use every n-th frame of the window (k + n, k + 2n, ...).")                     \
  X(double, stereo_min_range_m, stereo.min_range_m,                                               \
    "Stereo depth (rig with a right image, no depth topic): nearest range matched (m); sets "     \
    "the disparity search fx B / z rounded up to 16.")                                            \
  X(double, stereo_max_range_m, stereo.max_range_m, "Stereo depth: farther is invalid (m).")      \
  X(int32, stereo_block_size_px, stereo.block_size_px, "Stereo depth: SGBM block (odd px).")      \
  X(int32, stereo_uniqueness_percent, stereo.uniqueness_percent,                                  \
    "Stereo depth: SGBM uniqueness margin (%).")                                                  \
  X(int32, stereo_disp12_max_diff_px, stereo.disp12_max_diff_px,                                  \
    "Stereo depth: left-right consistency tolerance (px).")                                       \
  X(int32, stereo_speckle_window_px, stereo.speckle_window_px,                                    \
    "Stereo depth: remove disparity speckles smaller than this (px; 0 = off).")                   \
  X(string, stereo_mode, stereo.mode, "Stereo depth: SGBM mode sgbm, hh or 3way.")                \
  X(bool, p2p_fusion_align, p2p_fusion_align,                                                     \
    "Depth fusion: correct each neighbour frame's pitch, roll and height against the frame's "    \
    "own depth before fusing.")                                                                   \
  X(int32, p2p_fusion_neighbor_stride, p2p_fusion_neighbor_stride,                                \
    "Depth fusion: the neighbours are the fused depth on every n-th row and column (1 = all).")   \
  X(double, p2p_fusion_max_range_m, p2p_fusion_max_range_m,                                       \
    "Depth fusion: a neighbour frame's depth farther than this from its camera is not used (m).") \
  X(double, p2p_disparity_noise_px, p2p_disparity_noise_px,                                       \
    "Depth fusion: stereo disparity noise (px); depth sigma = z^2 this / (fx baseline).")         \
  X(double, p2p_stereo_baseline_m, p2p_stereo_baseline_m,                                         \
    "Depth fusion: stereo baseline (m) of the depth camera.")                                     \
  X(double, p2p_fusion_gate_sigmas, p2p_fusion_gate_sigmas,                                       \
    "Depth fusion: a sample further than this many sigmas (+ 5 cm) from the pixel's depth is "    \
    "another surface and not fused.")

LABEL_FLAGS(ROUGHLABEL_DEFINE_FLAG)
// Names of enum fields.
DEFINE_string(imu_filter, roughlabel::imu::ImuFilterName(kDefaults.metric.filter).c_str(),
              "sma_raw | sma_energy | mean_smooth | gaussian_smooth | bandpower.");
// Two numbers, and a number or a word.
DEFINE_string(imu_band_hz,
              (ShortNumber(kDefaults.metric.band_low_hz) + "," +
               ShortNumber(kDefaults.metric.band_high_hz))
                  .c_str(),
              "bandpower: the band LOW,HIGH in Hz (HIGH below half the IMU rate).");
DEFINE_string(imu_speed_exponent,
              kDefaults.speed_normalization.exponent
                  ? ShortNumber(*kDefaults.speed_normalization.exponent).c_str()
                  : "fit",
              "--imu_speed_normalize: k in [0, 5], or 'fit' (least squares of log m on log v over "
              "the session's samples faster than --imu_speed_min_mps).");
DEFINE_string(imu_classes, roughlabel::imu::ImuClassesName(kDefaults.classes).c_str(),
              "coarse (Table 3.1) | fine (0-35) | continuous.");
DEFINE_string(yaw_rate_source,
              roughlabel::pipeline::YawRateSourceName(kDefaults.yaw_rate_source).c_str(),
              "Yaw rate for dead reckoning: gyro | odom.");
DEFINE_string(sync, roughlabel::trajectory::SyncModeName(kDefaults.sync.mode).c_str(),
              "stamp: startIndex = first path sample at t_cam + time_offset_s; index: the thesis's "
              "round(k / f_cam * f_imu) (eq. 4.2-4.3).");
DEFINE_string(path_clip, roughlabel::labeling::PathClipName(kDefaults.projection.clip).c_str(),
              "first_exit | thesis (keep every in-image point).");
DEFINE_string(footprint, roughlabel::labeling::FootprintName(kDefaults.labeler.footprint).c_str(),
              "thesis (725 px at the bottom, 1 px narrower per side per path point) | metric (the "
              "ground between the wheel tracks, --vehicle_width_m apart, projected; issue 20).");
// Shared with `evaluate` (its footprint truth width); not given = the rig's `vehicle_width_m`,
// or 1.4 m.
DECLARE_double(vehicle_width_m);
DEFINE_string(p2p_neighbors,
              roughlabel::pipeline::P2PNeighborsName(kDefaults.p2p_neighbors).c_str(),
              "labeled (thesis) | all_valid depth pixels.");
DEFINE_string(p2p_fusion, roughlabel::pipeline::P2PFusionName(kDefaults.p2p_fusion).c_str(),
              "auto (window with --calibration or --trajectory, else none) | none (each frame's "
              "own depth, the labels before issue 20) | window (fuse the depth of the frames "
              "around each frame into it, by the path's poses; issue 20).");
// Not a LabelOptions field: the session always times its stages (LabelSummary::stages).
DEFINE_bool(timing, false,
            "Print the wall seconds of each stage (bag read and decode, IMU metric and path, "
            "per-frame labels, encoding and writing, p2p) on stderr; changes no output.");
// An optional field: empty = the rig's or the calibration's offset.
DEFINE_string(time_offset_override_s, "",
              "Camera-IMU offset (t_imu = t_cam + offset) replacing the rig's; empty = rig.");

namespace roughlabel::apps {

const FieldFlags& LabelFieldFlags() {
  static const FieldFlags fields = {LABEL_FLAGS(ROUGHLABEL_FIELD_FLAG){"bag_path", "bag"},
                                    {"rig_path", "rig"},
                                    {"out_dir", "out"},
                                    {"metric.filter", "imu_filter"},
                                    {"metric.band_low_hz", "imu_band_hz"},
                                    {"metric.band_high_hz", "imu_band_hz"},
                                    {"metric.window_samples", "imu_window"},
                                    {"speed_normalization.exponent", "imu_speed_exponent"},
                                    {"classes", "imu_classes"},
                                    {"sync.mode", "sync"},
                                    {"time_offset_override_s", "time_offset_override_s"},
                                    {"projection.clip", "path_clip"},
                                    {"labeler.footprint", "footprint"},
                                    {"vehicle_width_m", "vehicle_width_m"},
                                    {"p2p_neighbors", "p2p_neighbors"},
                                    {"p2p_fusion", "p2p_fusion"},
                                    {"threads", "threads"}};
  return fields;
}

namespace {

// The flags of this command and the shared ones, for the manifest.
std::map<std::string, std::string> ManifestFlags() {
  std::map<std::string, std::string> out;
  std::vector<gflags::CommandLineFlagInfo> all;
  gflags::GetAllFlags(&all);
  for (const auto& f : all) {
    // --overwrite, --verbose and --timing change no output byte: a replaced folder equals a
    // clean run's, --verbose only shows the libraries' log output, --timing prints on stderr.
    if (f.name == "overwrite" || f.name == "verbose" || f.name == "timing") continue;
    if (f.filename.find("label_command.cc") != std::string::npos ||
        f.filename.find("apps/flags.cc") != std::string::npos) {
      out[f.name] = f.current_value;
    }
  }
  return out;
}

// A whole finite number, or nothing.
std::optional<double> ParseNumber(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

// --imu_band_hz LOW,HIGH (ranges: ImuMetricOptions::Check, the Nyquist limit: RoughnessMetric).
Status ParseBand(const std::string& text, imu::ImuMetricOptions* metric) {
  const size_t comma = text.find(',');
  const auto low = ParseNumber(text.substr(0, comma));
  const auto high = comma == std::string::npos ? std::nullopt : ParseNumber(text.substr(comma + 1));
  if (!low || !high) {
    return Status::Error("--imu_band_hz '" + text +
                         "' is not two frequencies LOW,HIGH in Hz (e.g. 1,30)");
  }
  metric->band_low_hz = *low;
  metric->band_high_hz = *high;
  return Status::Ok();
}

// The enum and optional fields, from their names. Returns the first bad name's message.
Status ApplyNamedFlags(pipeline::LabelOptions& o) {
  ROUGHLABEL_ASSIGN_OR_RETURN(o.metric.filter, imu::ParseImuFilter(FLAGS_imu_filter));
  ROUGHLABEL_ASSIGN_OR_RETURN(o.classes, imu::ParseImuClasses(FLAGS_imu_classes));
  ROUGHLABEL_ASSIGN_OR_RETURN(o.yaw_rate_source,
                              pipeline::ParseYawRateSource(FLAGS_yaw_rate_source));
  ROUGHLABEL_ASSIGN_OR_RETURN(o.sync.mode, trajectory::ParseSyncMode(FLAGS_sync));
  ROUGHLABEL_ASSIGN_OR_RETURN(o.projection.clip, labeling::ParsePathClip(FLAGS_path_clip));
  ROUGHLABEL_ASSIGN_OR_RETURN(o.p2p_neighbors, pipeline::ParseP2PNeighbors(FLAGS_p2p_neighbors));
  ROUGHLABEL_ASSIGN_OR_RETURN(o.p2p_fusion, pipeline::ParseP2PFusion(FLAGS_p2p_fusion));
  ROUGHLABEL_ASSIGN_OR_RETURN(o.labeler.footprint, labeling::ParseFootprint(FLAGS_footprint));
  if (FlagGiven("vehicle_width_m")) o.vehicle_width_m = FLAGS_vehicle_width_m;
  ROUGHLABEL_RETURN_IF_ERROR(ParseBand(FLAGS_imu_band_hz, &o.metric));
  if (FLAGS_imu_speed_exponent == "fit") {
    o.speed_normalization.exponent.reset();
  } else {
    const auto k = ParseNumber(FLAGS_imu_speed_exponent);
    if (!k) {
      return Status::Error("--imu_speed_exponent '" + FLAGS_imu_speed_exponent +
                           "' is neither 'fit' nor a number (e.g. 0.8)");
    }
    o.speed_normalization.exponent = *k;
  }
  if (!FLAGS_time_offset_override_s.empty()) {
    char* end = nullptr;
    const double v = std::strtod(FLAGS_time_offset_override_s.c_str(), &end);
    if (end == FLAGS_time_offset_override_s.c_str() || *end != '\0' || !std::isfinite(v)) {
      return Status::Error("--time_offset_override_s '" + FLAGS_time_offset_override_s +
                           "' is not a number of seconds");
    }
    o.time_offset_override_s = v;
  }
  return Status::Ok();
}

}  // namespace

StatusOr<pipeline::LabelOptions> LabelOptionsFromFlags() {
  pipeline::LabelOptions options;
  options.bag_path = FLAGS_bag;
  options.rig_path = FLAGS_rig;
  options.out_dir = FLAGS_out;
  options.topics_override = TopicOverrideFlags();
  LABEL_FLAGS(ROUGHLABEL_SET_FIELD)
  ROUGHLABEL_RETURN_IF_ERROR(ApplyNamedFlags(options));
  options.threads = ThreadsFlag(options.threads);
  options.overwrite = FLAGS_overwrite;
  options.flags = ManifestFlags();
  options.command_line = "roughlabel label";
  for (const auto& [name, value] : options.flags) {
    if (FlagGiven(name.c_str())) options.command_line += " --" + name + "=" + value;
  }
  return options;
}

int RunLabel(const Args& args) {
  const std::string cmd = "label";
  if (!args.empty()) {
    return Fail(cmd, "unexpected argument '" + args[0] + "' (use --bag B --rig R --out DIR)");
  }
  auto options = LabelOptionsFromFlags();
  if (!options.ok()) return Fail(cmd, options.status().message());
  auto summary = pipeline::LabelSession(*options);
  if (!summary.ok()) {
    return Fail(cmd, WithFlagNames(summary.status().message(), LabelFieldFlags()));
  }
  std::cout << pipeline::FormatLabelSummary(*summary) << "\n";
  if (FLAGS_timing) std::cerr << pipeline::FormatLabelStages(*summary) << std::flush;
  return 0;
}

}  // namespace roughlabel::apps
