// LabelOptions: validation, the names of its enums, and the run summary printed by `label`.
#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>

#include "roughlabel/core/options_check.h"
#include "roughlabel/pipeline/label_session.h"
#include "roughlabel/pointcloud/roughness.h"

namespace roughlabel::pipeline {

Status LabelOptions::Check() const {
  ROUGHLABEL_RETURN_IF_ERROR(InField("metric", metric.Check()));
  // Checked without normalisation too: a nonsense value is a typo either way.
  ROUGHLABEL_RETURN_IF_ERROR(InField("speed_normalization", speed_normalization.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(InField("stereo", stereo.Check()));
  // Parsed only when --p2p runs, but a misspelt mode is refused on every run.
  if (const auto mode = pointcloud::ParseP2PMode(p2p_mode); !mode.ok()) {
    return Status::Error("`p2p_mode`: " + mode.status().message());
  }
  ROUGHLABEL_RETURN_IF_ERROR(InField("sync", sync.Check()));
  if (time_offset_override_s) {
    ROUGHLABEL_CHECK_FIELD(InRange(*time_offset_override_s, -86400.0, 86400.0),
                           "time_offset_override_s", "in [-86400, 86400] s",
                           *time_offset_override_s);
  }
  ROUGHLABEL_RETURN_IF_ERROR(InField("projection", projection.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(InField("labeler", labeler.Check()));
  ROUGHLABEL_CHECK_FIELD(vehicle_width_m == 0.0 || InRange(vehicle_width_m, 0.01, 10.0),
                         "vehicle_width_m", "0 (the rig's) or in [0.01, 10] m", vehicle_width_m);
  ROUGHLABEL_RETURN_IF_ERROR(InField("occlusion", occlusion.Check()));
  ROUGHLABEL_CHECK_FIELD(InRange(min_speed_mps, 0.0, 100.0), "min_speed_mps", "in [0, 100] m/s",
                         min_speed_mps);
  ROUGHLABEL_CHECK_FIELD(overlay_format == "jpg" || overlay_format == "png", "overlay_format",
                         "jpg or png", "'" + overlay_format + "'");
  ROUGHLABEL_CHECK_FIELD(max_frames >= 0, "max_frames", ">= 0 (0 = all)", max_frames);
  ROUGHLABEL_CHECK_FIELD(threads >= 0, "threads", ">= 0 (0 = all cores)", threads);
  ROUGHLABEL_RETURN_IF_ERROR(InField("streams", streams.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(InField("imu_mounting", imu_mounting.Check()));
  ROUGHLABEL_CHECK_FIELD(InRange(min_labeled_fraction, 0.0, 1.0), "min_labeled_fraction",
                         "in [0, 1]", min_labeled_fraction);
  // Checked without --p2p too: a nonsense value is a typo either way.
  ROUGHLABEL_CHECK_FIELD(Positive(p2p_radius_m) && p2p_radius_m <= 10.0, "p2p_radius_m",
                         "in (0, 10] m", p2p_radius_m);
  ROUGHLABEL_CHECK_FIELD(InRange(p2p_fusion_frames_after, 0, 100), "p2p_fusion_frames_after",
                         "in 0..100 frames", p2p_fusion_frames_after);
  ROUGHLABEL_CHECK_FIELD(InRange(p2p_fusion_frames_before, 0, 100), "p2p_fusion_frames_before",
                         "in 0..100 frames", p2p_fusion_frames_before);
  ROUGHLABEL_CHECK_FIELD(InRange(p2p_fusion_frame_step, 1, 100), "p2p_fusion_frame_step",
                         "in 1..100 frames", p2p_fusion_frame_step);
  ROUGHLABEL_CHECK_FIELD(InRange(p2p_fusion_neighbor_stride, 1, 16), "p2p_fusion_neighbor_stride",
                         "in 1..16", p2p_fusion_neighbor_stride);
  ROUGHLABEL_RETURN_IF_ERROR(
      AllInRange({{"p2p_fusion_max_range_m", p2p_fusion_max_range_m, 0.0, 1000.0, "m", true},
                  {"p2p_fusion_gate_sigmas", p2p_fusion_gate_sigmas, 0.0, 100.0, "", true},
                  {"p2p_disparity_noise_px", p2p_disparity_noise_px, 0.0, 100.0, "px", true},
                  {"p2p_stereo_baseline_m", p2p_stereo_baseline_m, 0.0, 100.0, "m", true}}));
  return Status::Ok();
}

double VehicleWidthM(const LabelOptions& options, const Rig& rig) {
  if (options.vehicle_width_m > 0.0) return options.vehicle_width_m;
  return rig.vehicle_width_m > 0.0 ? rig.vehicle_width_m : kDefaultVehicleWidthM;
}

std::string YawRateSourceName(YawRateSource source) {
  return source == YawRateSource::kOdom ? "odom" : "gyro";
}

std::string P2PNeighborsName(P2PNeighbors neighbors) {
  return neighbors == P2PNeighbors::kAllValid ? "all_valid" : "labeled";
}

StatusOr<YawRateSource> ParseYawRateSource(const std::string& name) {
  if (name == "gyro") return YawRateSource::kGyro;
  if (name == "odom") return YawRateSource::kOdom;
  return Status::Error("unknown --yaw_rate_source '" + name + "': use gyro or odom");
}

StatusOr<P2PFusion> ParseP2PFusion(const std::string& name) {
  if (name == "auto") return P2PFusion::kAuto;
  if (name == "none") return P2PFusion::kNone;
  if (name == "window") return P2PFusion::kWindow;
  return Status::Error("unknown --p2p_fusion '" + name +
                       "': use auto (window with --calibration or --trajectory, else none), "
                       "none (per-frame depth) or window");
}

std::string P2PFusionName(P2PFusion fusion) {
  switch (fusion) {
    case P2PFusion::kNone:
      return "none";
    case P2PFusion::kWindow:
      return "window";
    default:
      return "auto";
  }
}

bool P2PFusionActive(const LabelOptions& o) {
  if (!o.p2p) return false;
  if (o.p2p_fusion == P2PFusion::kWindow) return true;
  return o.p2p_fusion == P2PFusion::kAuto &&
         (!o.calibration_path.empty() || !o.trajectory_path.empty());
}

StatusOr<P2PNeighbors> ParseP2PNeighbors(const std::string& name) {
  if (name == "labeled") return P2PNeighbors::kLabeled;
  if (name == "all_valid") return P2PNeighbors::kAllValid;
  return Status::Error("unknown --p2p_neighbors '" + name + "': use labeled or all_valid");
}

std::string FormatLabelSummary(const LabelSummary& s) {
  std::ostringstream out;
  out.precision(3);
  out << "IMU " << s.imu_samples << " samples over " << s.duration_s << " s, path "
      << s.path_length_m << " m";
  const int dropped = s.imu_health.non_finite_dropped + s.odom_health.non_finite_dropped;
  if (dropped > 0) {
    out << " (" << s.imu_health.non_finite_dropped << " IMU and "
        << s.odom_health.non_finite_dropped << " odometry samples with NaN/inf dropped)";
  }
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
    if (s.frames_extracted > 0) out << ", " << s.frames_extracted << " frames extracted";
    if (s.occlusion_active) {
      out << "; occlusion check removed " << s.occluded_pixels << " pixels in "
          << s.occlusion_frames_checked << " frames";
      if (s.occlusion_frames_without_depth > 0) {
        out << " (" << s.occlusion_frames_without_depth << " labeled frames without depth)";
      }
    }
  }
  out << " in " << s.seconds << " s -> " << s.out_dir;
  return out.str();
}

std::string FormatLabelStages(const LabelSummary& s) {
  const LabelStageTimes& t = s.stages;
  std::ostringstream out;
  const double frames = std::max(1, s.frames);
  auto line = [&](const char* stage, double seconds, const char* what) {
    char buf[200];
    std::snprintf(buf, sizeof(buf), "timing: %-16s %9.4f s %9.3f ms/frame  %s\n", stage, seconds,
                  1e3 * seconds / frames, what);
    out << buf;
  };
  line("total", s.seconds, "wall");
  line("open", t.open_s, "wall");
  line("read_signals", t.read_signals_s, "wall");
  line("compute_path", t.compute_path_s, "wall");
  line("setup_frames", t.setup_frames_s, "wall");
  line("frames", t.frames_s, "wall");
  line("frame_read", t.frame_read_s, "wall, reading thread");
  line("frame_label", t.frame_label_s, "wall, reading thread");
  line("frame_wait", t.frame_wait_s, "wall, reading thread");
  line("signal_outputs", t.signal_outputs_s, "pool job");
  line("checksum", t.checksum_s, "pool job");
  line("job_images", t.job_images_s, "summed over the pool");
  line("job_overlay", t.job_overlay_s, "summed over the pool");
  line("job_p2p", t.job_p2p_s, "summed over the pool");
  line("finish", t.finish_s, "wall");
  out << "timing: " << s.frames << " frames, pool of " << t.pool_threads << " thread"
      << (t.pool_threads == 1 ? " (inline)" : "s") << "\n";
  return out.str();
}

}  // namespace roughlabel::pipeline
