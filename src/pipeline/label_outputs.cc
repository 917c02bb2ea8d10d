#include "label_outputs.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "roughlabel/core/version.h"
#include "roughlabel/io/files.h"
#include "roughlabel/io/rig_io.h"
#include "roughlabel/labeling/render.h"

namespace roughlabel::pipeline {

nlohmann::ordered_json P2PFusionParametersJson(const LabelOptions& o) {
  return {{"frames_before", o.p2p_fusion_frames_before},
          {"frames_after", o.p2p_fusion_frames_after},
          {"frame_step", o.p2p_fusion_frame_step},
          {"align", o.p2p_fusion_align},
          {"neighbor_stride", o.p2p_fusion_neighbor_stride},
          {"max_range_m", o.p2p_fusion_max_range_m},
          {"disparity_noise_px", o.p2p_disparity_noise_px},
          {"stereo_baseline_m", o.p2p_stereo_baseline_m},
          {"gate_sigmas", o.p2p_fusion_gate_sigmas}};
}
namespace {

std::string Num(double v, const char* fmt = "%.9f") {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

}  // namespace

std::string MetricCsv(const Path& path, const std::vector<double>& a,
                      const std::vector<double>& metric, const std::vector<double>& speed,
                      const std::vector<double>& yaw_rate, imu::ImuClasses classes) {
  std::string out = "t,a,metric,class,speed,yaw_rate\n";
  out.reserve(path.size() * 80);
  char buf[256];
  for (size_t i = 0; i < path.size(); ++i) {
    const float label = imu::LabelValue(metric[i], classes);
    std::snprintf(buf, sizeof(buf), "%.9f,%.9g,%.9g,%.9g,%.9g,%.9g\n", path[i].t_s, a[i], metric[i],
                  static_cast<double>(label), speed[i], yaw_rate[i]);
    out += buf;
  }
  return out;
}

cv::Mat SignalPlot(const Path& path, const std::vector<double>& a,
                   const std::vector<double>& metric, const std::vector<double>& speed,
                   const imu::ImuMetricOptions& metric_options,
                   const imu::SpeedNormalizationOptions& speed_normalization,
                   imu::ImuClasses classes) {
  std::vector<double> t(path.size());
  for (size_t i = 0; i < path.size(); ++i) t[i] = path[i].t_s;
  std::vector<labeling::PlotPanel> panels;
  labeling::PlotPanel raw;
  raw.title = "a(t) = (R_robot_from_imu acc)_z - g  [m/s^2]  (fig. 3.1)";
  raw.t = t;
  raw.y = a;
  raw.colour = cv::Vec3b(90, 90, 90);
  panels.push_back(raw);
  labeling::PlotPanel m;
  m.title =
      "roughness metric m(t): " + imu::ImuFilterName(metric_options.filter) + ", window " +
      std::to_string(imu::EffectiveWindow(metric_options)) + " samples" +
      (metric_options.filter == imu::ImuFilter::kGaussianSmooth
           ? ", sigma " + Num(imu::EffectiveSigma(metric_options), "%.3g")
           : std::string()) +
      (metric_options.filter == imu::ImuFilter::kBandPower
           ? ", band " + Num(metric_options.band_low_hz, "%g") + "-" +
                 Num(metric_options.band_high_hz, "%g") + " Hz"
           : std::string()) +
      (speed_normalization.enabled
           ? ", speed-normalised to " + Num(speed_normalization.reference_speed_mps, "%g") + " m/s"
           : std::string()) +
      (metric_options.filter == imu::ImuFilter::kSmaRaw ? "  [m/s^2]" : "  [m^2/s^4]");
  m.t = t;
  m.y = metric;
  m.colour = cv::Vec3b(30, 90, 200);
  panels.push_back(m);
  if (classes != imu::ImuClasses::kContinuous) {
    labeling::PlotPanel c;
    c.title = std::string("class (") + imu::ImuClassesName(classes) +
              (classes == imu::ImuClasses::kCoarse ? ", Table 3.1)" : ", 0-35)");
    c.t = t;
    c.y.resize(metric.size());
    for (size_t i = 0; i < metric.size(); ++i) c.y[i] = imu::LabelValue(metric[i], classes);
    c.colour = cv::Vec3b(200, 40, 40);
    c.steps = true;
    panels.push_back(c);
  }
  labeling::PlotPanel v;
  v.title = "forward speed (odometry, interpolated to the IMU stamps)  [m/s]";
  v.t = t;
  v.y = speed;
  v.colour = cv::Vec3b(20, 150, 40);
  panels.push_back(v);
  return labeling::RenderTimeSeriesPlot(panels);
}

StatusOr<std::pair<std::string, std::string>> BagChecksum(const std::string& path) {
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) return Status::Error("cannot stat " + path + ": " + ec.message());
  constexpr uint64_t kFull = 1ULL << 30, kPiece = 64ULL << 20;
  if (size <= kFull) {
    ROUGHLABEL_ASSIGN_OR_RETURN(std::string sum, io::FileChecksum(path));
    return std::make_pair(std::string("fnv1a64"), sum);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error("cannot open " + path);
  uint64_t hash = 1469598103934665603ULL;
  auto mix = [&hash](uint8_t b) {
    hash ^= b;
    hash *= 1099511628211ULL;
  };
  std::vector<char> buffer(1 << 20);
  for (uint64_t begin : {uint64_t{0}, size / 2 - kPiece / 2, size - kPiece}) {
    in.seekg(static_cast<std::streamoff>(begin));
    uint64_t left = kPiece;
    while (left > 0 && in) {
      in.read(buffer.data(), static_cast<std::streamsize>(std::min<uint64_t>(left, buffer.size())));
      const std::streamsize n = in.gcount();
      for (std::streamsize i = 0; i < n; ++i) mix(static_cast<uint8_t>(buffer[i]));
      left -= static_cast<uint64_t>(n);
      if (n == 0) break;
    }
    in.clear();
  }
  for (int i = 0; i < 8; ++i) mix(static_cast<uint8_t>(size >> (8 * i)));
  std::ostringstream hex;
  hex << std::hex << std::setw(16) << std::setfill('0') << hash;
  return std::make_pair(std::string("fnv1a64-sampled"), hex.str());
}

std::string ManifestJson(const LabelOptions& o, const Rig& rig, const LabelSummary& s,
                         const nlohmann::ordered_json& run_identity,
                         const StatusOr<std::pair<std::string, std::string>>& sum) {
  nlohmann::ordered_json j;
  j["tool"] = "roughlabel label";
  j["version"] = kVersion;
  j["complete"] = true;
  j["command_line"] = o.command_line;
  nlohmann::ordered_json flags = nlohmann::ordered_json::object();
  for (const auto& [k, v] : o.flags) flags[k] = v;
  j["flags"] = flags;
  nlohmann::ordered_json input;
  input["bag"] = o.bag_path;
  input["bag_size_bytes"] = s.bag_bytes;
  if (sum.ok()) {
    input["bag_checksum_method"] = sum->first;
    input["bag_checksum"] = sum->second;
  }
  input["rig"] = o.rig_path;
  input["calibration"] = o.calibration_path;
  input["trajectory"] = o.trajectory_path;
  for (const auto& [key, file] : {std::pair<std::string, std::string>{"rig", o.rig_path},
                                  {"calibration", o.calibration_path},
                                  {"trajectory", o.trajectory_path}}) {
    if (file.empty()) continue;
    const auto c = io::FileChecksum(file);
    if (c.ok()) input[key + "_checksum"] = *c;
  }
  j["input"] = input;
  j["rig_used"] = io::RigToYaml(rig);
  nlohmann::ordered_json settings;
  settings["imu_filter"] = imu::ImuFilterName(o.metric.filter);
  settings["imu_window_samples"] = imu::EffectiveWindow(o.metric);
  settings["imu_gaussian_sigma_samples"] = imu::EffectiveSigma(o.metric);
  settings["imu_sample_rate_hz"] = s.imu_sample_rate_hz;
  if (o.metric.filter == imu::ImuFilter::kBandPower) {
    settings["imu_band_hz"] = {o.metric.band_low_hz, o.metric.band_high_hz};
  }
  settings["imu_speed_normalize"] = o.speed_normalization.enabled;
  if (o.speed_normalization.enabled) {
    const imu::SpeedNormalizationOptions& n = o.speed_normalization;
    settings["imu_speed_exponent"] =
        n.exponent ? nlohmann::ordered_json(*n.exponent) : nlohmann::ordered_json("fit");
    settings["imu_speed_exponent_used"] = s.speed_exponent;
    if (s.speed_fit) {
      settings["imu_speed_fit"] = {{"samples", s.speed_fit->samples},
                                   {"log_scale", s.speed_fit->log_scale},
                                   {"min_speed_mps", s.speed_fit->min_speed_mps},
                                   {"max_speed_mps", s.speed_fit->max_speed_mps}};
    }
    settings["imu_speed_min_mps"] = n.min_speed_mps;
    settings["imu_speed_reference_mps"] = n.reference_speed_mps;
  }
  settings["imu_classes"] = imu::ImuClassesName(o.classes);
  settings["yaw_rate_source"] = o.yaw_rate_source == YawRateSource::kGyro ? "gyro" : "odom";
  settings["sync"] = o.sync.mode == trajectory::SyncMode::kStamp ? "stamp" : "index";
  settings["time_offset_s"] = o.time_offset_override_s.value_or(rig.time_offset_s);
  settings["path_clip"] = labeling::PathClipName(o.projection.clip);
  settings["max_lookahead_s"] = o.projection.max_lookahead_s;
  settings["start_width_px"] = o.labeler.start_width_px;
  settings["shrink_px_per_point"] = o.labeler.shrink_px_per_point;
  settings["footprint"] = labeling::FootprintName(o.labeler.footprint);
  if (o.labeler.footprint == labeling::Footprint::kMetric) {
    settings["vehicle_width_m"] = VehicleWidthM(o, rig);
  }
  settings["max_label_rows"] = o.labeler.max_label_rows;
  settings["fill_gaps"] = o.labeler.fill_gaps;
  settings["min_speed_mps"] = o.min_speed_mps;
  settings["camera_model"] = o.no_images ? "none" : s.used_camera_info ? "CameraInfo" : "rig";
  if (!s.rectified_from.empty()) settings["rectified_from"] = s.rectified_from;
  if (!s.stereo_depth_from.empty()) settings["stereo_depth_from"] = s.stereo_depth_from;
  settings["p2p"] = o.p2p;
  if (P2PFusionActive(o)) {  // only then: a per-frame run's manifest stays as it was
    settings["p2p_fusion"] = P2PFusionParametersJson(o);
  }
  settings["occlusion_check"] = o.occlusion_check;
  if (o.occlusion_check) {
    settings["occlusion_min_tolerance_m"] = o.occlusion.min_tolerance_m;
    settings["occlusion_tolerance_per_m2"] = o.occlusion.tolerance_per_m2;
    settings["occlusion_tolerance_fraction"] = o.occlusion.tolerance_fraction;
  }
  if (o.write_label_time) settings["label_time"] = true;  // only then: manifests as before
  j["settings"] = settings;
  nlohmann::ordered_json counts;
  counts["imu_samples"] = s.imu_samples;
  counts["odom_samples"] = s.odom_samples;
  counts["imu_duration_s"] = s.duration_s;
  counts["path_length_m"] = s.path_length_m;
  counts["frames"] = s.frames;
  counts["frames_labeled"] = s.frames_labeled;
  nlohmann::ordered_json reasons = nlohmann::ordered_json::object();
  for (const auto& [k, v] : s.reasons) reasons[k] = v;
  counts["frames_without_label"] = reasons;
  auto stamps = [](const StampStats& st) {
    nlohmann::ordered_json x;
    x["count"] = st.count;
    x["out_of_order"] = st.out_of_order;
    x["duplicates"] = st.duplicates;
    x["zero_stamps"] = st.zero_stamps;
    return x;
  };
  counts["imu_stamps"] = stamps(s.imu_stamps);
  counts["odom_stamps"] = stamps(s.odom_stamps);
  counts["image_stamps"] = stamps(s.image_stamps);
  // Samples dropped by the stream check (trajectory/stream_check.h) and the largest gaps.
  counts["non_finite_dropped"] = {{"imu", s.imu_health.non_finite_dropped},
                                  {"odom", s.odom_health.non_finite_dropped}};
  counts["largest_gap_s"] = {{"imu", s.imu_health.largest_gap_s},
                             {"odom", s.odom_health.largest_gap_s}};
  if (std::isfinite(s.imu_gravity.angle_from_up_deg)) {
    counts["imu_gravity_angle_from_robot_up_deg"] = s.imu_gravity.angle_from_up_deg;
  }
  counts["occlusion"] = {{"active", s.occlusion_active},
                         {"note", s.occlusion_note},
                         {"frames_checked", s.occlusion_frames_checked},
                         {"frames_without_depth", s.occlusion_frames_without_depth},
                         {"pixels_removed", s.occluded_pixels}};
  j["counts"] = counts;
  j["run_identity"] = run_identity;
  return j.dump(2) + "\n";
}

}  // namespace roughlabel::pipeline
