#include "roughlabel/pipeline/calibration_report.h"

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "roughlabel/core/options_check.h"

namespace roughlabel::pipeline {
namespace {

// The trajectory's path as C.yaml records it: relative to C.yaml's folder when it is inside it
// (calibrate's default, trajectory.csv beside C.yaml), so that the calibration's bytes do not
// depend on where its folder is (a batch's shard and the merged folder, a moved folder).
std::string TrajectoryFromYaml(const std::string& yaml_path, const std::string& trajectory) {
  namespace fs = std::filesystem;
  const fs::path rel = fs::path(trajectory).lexically_relative(fs::path(yaml_path).parent_path());
  if (rel.empty() || *rel.begin() == "..") return trajectory;
  return rel.generic_string();
}

std::string Num(double x, int precision = 9) {
  std::ostringstream s;
  s << std::setprecision(precision) << x;
  return s.str();
}

// One line per ceres::Solve: where the solver's time went (Ceres's Summary split).
std::string SolveBreakdown(const calibration::CalibrationResult& r) {
  std::string out;
  for (const auto& rec : r.solves) {
    out += "    " + rec.stage + ": " + std::to_string(rec.iterations) + " iterations, " +
           Num(rec.total_time_s, 4) + " s (Jacobians " + Num(rec.jacobian_time_s, 4) +
           " s, residuals " + Num(rec.residual_time_s, 4) + " s, linear solver " +
           Num(rec.linear_solver_time_s, 4) + " s)\n";
  }
  return out;
}

// Inside a double-quoted YAML scalar: no quote or backslash.
std::string YamlQuoted(std::string text) {
  for (char& c : text) {
    if (c == '"') c = '\'';
    if (c == '\\') c = '/';
  }
  return text;
}

}  // namespace

std::string ParameterVerdict(const calibration::ParameterEstimate& p) {
  if (!std::isfinite(p.posterior_sigma)) return "unknown";
  return p.data_determined ? "data" : "prior";
}

Status CalibrationVerdictOptions::Check() const {
  return AllPositive({{"max_rotation_prior_sigmas", max_rotation_prior_sigmas},
                      {"max_translation_prior_sigmas", max_translation_prior_sigmas},
                      {"max_reprojection_rms_px", max_reprojection_rms_px}});
}

std::string CalibrationVerdict(const CalibrateSessionSummary& s,
                               const CalibrationVerdictOptions& o) {
  const calibration::CalibrationResult& r = s.result;
  const std::string again =
      "; see the report, fix the cause (rig's initial extrinsics, --calib_max_iterations, the "
      "session) and run calibrate again";
  if (!r.converged) {
    return "failed: the solve did not converge (" + r.termination + ")" + again;
  }
  if (!std::isfinite(r.time_offset_s) || !r.cam_from_robot.matrix().allFinite() ||
      !std::isfinite(r.speed_scale) || !std::isfinite(r.gyro_bias_radps)) {
    return "failed: a solved value is not finite" + again;
  }
  if (!r.covariance_ok) {
    return "failed: no standard deviations (" + r.covariance_message + ")" + again;
  }
  for (const auto& p : r.parameters) {
    if (!std::isfinite(p.posterior_sigma) || !std::isfinite(p.value)) {
      return "failed: the standard deviation of " + p.name + " is not finite" + again;
    }
  }
  const Eigen::Isometry3d delta = s.initial_rig.cam_from_robot * r.cam_from_robot.inverse();
  const double rotation_rad = Eigen::AngleAxisd(delta.rotation()).angle();
  const double rotation_limit = o.max_rotation_prior_sigmas * s.initial_rig.sigmas.rotation_rad;
  if (rotation_rad > rotation_limit) {
    return "failed: the camera rotation moved " + Num(rotation_rad * 180.0 / M_PI, 4) +
           " deg from the nominal rig, more than " + Num(o.max_rotation_prior_sigmas, 3) +
           " prior sigmas (" + Num(rotation_limit * 180.0 / M_PI, 4) + " deg)" + again;
  }
  const Eigen::Vector3d p0 = s.initial_rig.cam_from_robot.inverse().translation();
  const Eigen::Vector3d p1 = r.cam_from_robot.inverse().translation();
  const double moved_m = (p1 - p0).norm();
  const double move_limit = o.max_translation_prior_sigmas * s.initial_rig.sigmas.translation_m;
  if (moved_m > move_limit) {
    return "failed: the camera position moved " + Num(moved_m, 4) +
           " m from the nominal rig, more than " + Num(o.max_translation_prior_sigmas, 3) +
           " prior sigmas (" + Num(move_limit, 4) + " m)" + again;
  }
  if (!(r.final_reprojection_rms_px <= o.max_reprojection_rms_px)) {
    return "failed: the reprojection RMS after the solve is " +
           Num(r.final_reprojection_rms_px, 4) + " px (more than " +
           Num(o.max_reprojection_rms_px, 3) + " px)" + again;
  }
  return "usable";
}

std::string KeyframeStatesCsv(const calibration::CalibrationResult& r) {
  std::ostringstream c;
  c << std::setprecision(17) << "t_s,x_m,y_m,theta_rad,z_m,roll_rad,pitch_rad\n";
  for (size_t k = 0; k < r.keyframe_poses.size(); ++k) {
    const PathSample& p = r.keyframe_poses[k];
    const Eigen::Vector3d tilt =
        k < r.keyframe_tilts.size() ? r.keyframe_tilts[k] : Eigen::Vector3d::Zero();
    c << p.t_s << ',' << p.x_m << ',' << p.y_m << ',' << p.theta_rad << ',' << tilt[0] << ','
      << tilt[1] << ',' << tilt[2] << '\n';
  }
  return c.str();
}

std::string CalibrationExtraYaml(const CalibrateSessionSummary& s) {
  const auto& r = s.result;
  const calibration::FrontEndSummary& f = s.front_end;
  std::ostringstream y;
  y << std::setprecision(9);
  y << "# Calibration (SPEC §8): one standard deviation per parameter from ceres::Covariance.\n"
       "# rotation_*: about the robot axes (left perturbation of robot_from_cam); camera_*: the\n"
       "# camera's position in the robot frame. observability: data = the data determined it\n"
       "# (posterior sigma well below the prior sigma), prior = only the prior did.\n";
  y << "std_devs:\n";
  for (const auto& p : r.parameters) {
    y << "  " << p.name << ": "
      << (std::isfinite(p.posterior_sigma) ? Num(p.posterior_sigma) : ".nan") << "\n";
  }
  y << "observability:\n";
  for (const auto& p : r.parameters) {
    y << "  " << p.name << ": " << ParameterVerdict(p) << "\n";
  }
  y << "calibration:\n"
    << "  verdict: \"" << YamlQuoted(s.verdict) << "\"\n"
    << "  bag: \"" << s.bag_path << "\"\n"
    << "  nominal_rig: \"" << s.rig_path << "\"\n"
    << "  trajectory: \"" << TrajectoryFromYaml(s.out_path, s.trajectory_path) << "\"\n"
    << "  speed_scale: " << Num(r.speed_scale) << "\n"
    << "  gyro_bias_radps: " << Num(r.gyro_bias_radps) << "\n"
    << "  coarse_time_offset_s: " << Num(f.coarse_time_offset_s) << "\n"
    << "  reprojection_rms_px: {before: " << Num(r.initial_reprojection_rms_px, 5)
    << ", after: " << Num(r.final_reprojection_rms_px, 5) << "}\n"
    << "  keyframes: " << r.num_keyframes << "\n"
    << "  landmarks: " << r.num_landmarks << "\n";
  return y.str();
}

std::string FormatCalibrationReport(const CalibrateSessionSummary& s) {
  const auto& r = s.result;
  const calibration::FrontEndSummary& f = s.front_end;
  const calibration::FeatureTrackerStats& ft = f.tracker;
  std::ostringstream t;
  t << std::setprecision(6);
  t << "roughlabel calibrate: " << s.bag_path << "\n"
    << "  verdict        " << s.verdict << "\n"
    << "  sensor streams IMU " << s.imu_health.samples_read << " samples ("
    << s.imu_health.non_finite_dropped << " non-finite dropped, largest gap "
    << s.imu_health.largest_gap_s << " s), odometry " << s.odom_health.samples_read << " ("
    << s.odom_health.non_finite_dropped << " dropped, largest gap " << s.odom_health.largest_gap_s
    << " s); gravity " << s.imu_gravity.angle_from_up_deg << " deg from robot +z\n"
    << "  session        " << f.duration_s << " s, " << f.frames << " images ("
    << f.frames_with_depth << " with depth), " << f.keyframes << " keyframes\n"
    << "  front end      " << f.tracks << " tracks started, " << f.tracks_used
    << " in >= 2 keyframes; rejected: " << ft.rejected_klt << " KLT, "
    << ft.rejected_forward_backward << " forward-backward, " << ft.rejected_ransac << " RANSAC; "
    << s.front_end_time_s << " s\n"
    << "  affine patches " << ft.affine_refined << " positions refined, " << ft.affine_failed
    << " failed (KLT kept; " << ft.affine_outside << " outside the image, "
    << ft.affine_not_converged << " not converged, " << ft.affine_low_ncc << " low correlation, "
    << ft.affine_far_from_klt << " far from the KLT, " << ft.affine_no_template
    << " without a template), " << ft.affine_retemplated << " templates re-taken\n"
    << "  coarse offset  " << f.coarse_time_offset_s * 1e3 << " ms (correlation "
    << f.coarse_correlation << ", " << f.image_yaw_samples << " image yaw increments)\n"
    << "  problem        " << r.num_landmarks << " landmarks, " << r.num_observations
    << " observations, " << f.ground_planes << " ground planes, " << r.num_outliers_removed
    << " outliers removed\n"
    << "  reprojection   RMS " << r.initial_reprojection_rms_px << " px before, "
    << r.final_reprojection_rms_px << " px after; depth RMS " << r.initial_depth_rms_m << " m -> "
    << r.final_depth_rms_m << " m\n"
    << "  solver         " << r.iterations << " iterations, " << r.solve_time_s << " s; "
    << r.termination << "\n"
    << SolveBreakdown(r)
    << (r.reanchored ? "  re-anchored    keyframe variables moved from the coarse offset to " +
                           Num(r.first_pass_time_offset_s * 1e3, 6) +
                           " ms and solved again (iterations and time: both passes)\n"
                     : std::string())
    << "  covariance     " << r.covariance_message << " (" << r.covariance_time_s << " s)\n"
    << "  time offset    " << r.time_offset_s * 1e3 << " ms (nominal "
    << s.initial_rig.time_offset_s * 1e3 << " ms)\n"
    << "  speed scale    " << r.speed_scale << ", gyro bias " << r.gyro_bias_radps << " rad/s\n"
    << (r.keyframe_velocities_mps.empty()
            ? std::string()
            : "  accel bias     " + Num(r.accel_bias_mps2.x(), 4) + " " +
                  Num(r.accel_bias_mps2.y(), 4) + " " + Num(r.accel_bias_mps2.z(), 4) +
                  " m/s^2 (robot axes; accelerometer factor on)\n")
    << "  odometry noise "
    << (f.speed_noise.samples == 0 ? std::string("not measurable (too few moving samples)")
                                   : Num(f.speed_noise.sigma, 4) + " m/s per sample at " +
                                         Num(1.0 / f.speed_noise.sample_period_s, 4) + " Hz (" +
                                         std::to_string(f.speed_noise.samples) + " samples)")
    << (f.speed_noise_used ? "" : "; dead reckoning weighted by --calib_dr_speed_sigma_mps alone")
    << "\n"
    << "  gyro noise     "
    << (f.gyro_noise.samples == 0 ? std::string("not measurable (too few samples)")
                                  : Num(f.gyro_noise.sigma, 4) + " rad/s per sample at " +
                                        Num(1.0 / f.gyro_noise.sample_period_s, 4) + " Hz")
    << (f.gyro_noise_used ? "" : "; not used") << "\n"
    << "  parameter                  value          sigma          prior sigma    verdict\n";
  for (const auto& p : r.parameters) {
    t << "  " << std::left << std::setw(26) << p.name << " " << std::setw(14) << p.value << " "
      << std::setw(14) << p.posterior_sigma << " " << std::setw(14) << p.prior_sigma << " "
      << ParameterVerdict(p) << "\n";
  }
  t << "  outputs        " << s.out_path << ", " << s.trajectory_path << " ("
    << s.trajectory_samples << " samples), " << s.report_json_path << "\n"
    << "  total time     " << s.total_time_s << " s\n";
  return t.str();
}

std::string CalibrationReportJson(const CalibrateSessionSummary& s) {
  const auto& r = s.result;
  const calibration::FrontEndSummary& f = s.front_end;
  const calibration::FeatureTrackerStats& ft = f.tracker;
  nlohmann::json j;
  j["verdict"] = s.verdict;
  j["bag"] = s.bag_path;
  j["non_finite_dropped"] = {{"imu", s.imu_health.non_finite_dropped},
                             {"odom", s.odom_health.non_finite_dropped}};
  j["largest_gap_s"] = {{"imu", s.imu_health.largest_gap_s}, {"odom", s.odom_health.largest_gap_s}};
  j["imu_gravity_angle_from_robot_up_deg"] = std::isfinite(s.imu_gravity.angle_from_up_deg)
                                                 ? nlohmann::json(s.imu_gravity.angle_from_up_deg)
                                                 : nlohmann::json(nullptr);
  j["rig"] = s.rig_path;
  j["out"] = s.out_path;
  j["trajectory"] = s.trajectory_path;
  j["duration_s"] = f.duration_s;
  j["frames"] = f.frames;
  j["frames_with_depth"] = f.frames_with_depth;
  j["keyframes"] = f.keyframes;
  j["tracks"] = f.tracks;
  j["tracks_used"] = f.tracks_used;
  j["rejected"] = {{"klt", ft.rejected_klt},
                   {"forward_backward", ft.rejected_forward_backward},
                   {"ransac", ft.rejected_ransac}};
  j["affine_patches"] = {
      {"refined", ft.affine_refined},         {"failed", ft.affine_failed},
      {"outside", ft.affine_outside},         {"not_converged", ft.affine_not_converged},
      {"low_ncc", ft.affine_low_ncc},         {"far_from_klt", ft.affine_far_from_klt},
      {"no_template", ft.affine_no_template}, {"retemplated", ft.affine_retemplated}};
  j["coarse_time_offset_s"] = f.coarse_time_offset_s;
  j["coarse_correlation"] = f.coarse_correlation;
  j["odometry_speed_noise"] = {{"samples", f.speed_noise.samples}, {"used", f.speed_noise_used}};
  j["odometry_speed_noise"]["sigma_mps"] =
      f.speed_noise.samples > 0 ? nlohmann::json(f.speed_noise.sigma) : nlohmann::json(nullptr);
  j["odometry_speed_noise"]["sample_period_s"] = f.speed_noise.samples > 0
                                                     ? nlohmann::json(f.speed_noise.sample_period_s)
                                                     : nlohmann::json(nullptr);
  j["gyro_noise"] = {{"samples", f.gyro_noise.samples}, {"used", f.gyro_noise_used}};
  j["gyro_noise"]["sigma_radps"] =
      f.gyro_noise.samples > 0 ? nlohmann::json(f.gyro_noise.sigma) : nlohmann::json(nullptr);
  j["landmarks"] = r.num_landmarks;
  j["observations"] = r.num_observations;
  j["ground_planes"] = f.ground_planes;
  j["outliers_removed"] = r.num_outliers_removed;
  j["reprojection_rms_px"] = {{"before", r.initial_reprojection_rms_px},
                              {"after", r.final_reprojection_rms_px}};
  j["depth_rms_m"] = {{"before", r.initial_depth_rms_m}, {"after", r.final_depth_rms_m}};
  j["iterations"] = r.iterations;
  j["solve_time_s"] = r.solve_time_s;
  j["covariance_time_s"] = r.covariance_time_s;
  j["solves"] = nlohmann::json::array();
  for (const auto& rec : r.solves) {
    j["solves"].push_back({{"stage", rec.stage},
                           {"iterations", rec.iterations},
                           {"total_time_s", rec.total_time_s},
                           {"jacobian_time_s", rec.jacobian_time_s},
                           {"residual_time_s", rec.residual_time_s},
                           {"linear_solver_time_s", rec.linear_solver_time_s}});
  }
  j["front_end_time_s"] = s.front_end_time_s;
  j["total_time_s"] = s.total_time_s;
  j["termination"] = r.termination;
  j["covariance"] = r.covariance_message;
  j["time_offset_s"] = r.time_offset_s;
  j["speed_scale"] = r.speed_scale;
  j["gyro_bias_radps"] = r.gyro_bias_radps;
  j["accelerometer_factor"] = !r.keyframe_velocities_mps.empty();
  j["reanchored"] = r.reanchored;
  if (r.reanchored) j["first_pass_time_offset_s"] = r.first_pass_time_offset_s;
  if (!r.keyframe_velocities_mps.empty()) {
    j["accel_bias_mps2"] = {r.accel_bias_mps2.x(), r.accel_bias_mps2.y(), r.accel_bias_mps2.z()};
  }
  std::vector<double> cfr;
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) cfr.push_back(r.cam_from_robot.matrix()(i, k));
  j["cam_from_robot"] = cfr;
  nlohmann::json params = nlohmann::json::array();
  for (const auto& p : r.parameters) {
    params.push_back({{"name", p.name},
                      {"value", p.value},
                      {"sigma", std::isfinite(p.posterior_sigma) ? nlohmann::json(p.posterior_sigma)
                                                                 : nlohmann::json()},
                      {"prior_sigma", p.prior_sigma},
                      {"verdict", ParameterVerdict(p)}});
  }
  j["parameters"] = params;
  return j.dump(2) + "\n";
}

}  // namespace roughlabel::pipeline
