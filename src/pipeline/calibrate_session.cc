#include "roughlabel/pipeline/calibrate_session.h"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <sstream>

#include "roughlabel/calibration/propagation.h"
#include "roughlabel/io/bag_reader.h"
#include "roughlabel/io/files.h"
#include "roughlabel/io/rig_io.h"

namespace roughlabel::pipeline {
namespace {


double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::string DirOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

void Override(std::string* value, const std::string& override_value) {
  if (!override_value.empty()) *value = override_value;
}

std::string Num(double x, int precision = 9) {
  std::ostringstream s;
  s << std::setprecision(precision) << x;
  return s.str();
}

// Settings OpenCV or the whitening would otherwise reject with an exception or a division by
// zero.
Status ValidateCalibrateOptions(const CalibrateSessionOptions& o) {
  const auto bad = [](const std::string& what) {
    return Status::Error("invalid calibration setting: " + what);
  };
  if (o.features.window_px < 3) return bad("--calib_klt_window_px must be at least 3 px");
  if (o.features.klt_max_iterations < 1 || o.features.klt_max_iterations > 100) {
    return bad("--calib_klt_max_iterations must be in 1..100 (OpenCV's range)");
  }
  if (!(o.features.klt_epsilon_px > 0.0)) return bad("--calib_klt_epsilon_px must be > 0");
  if (o.features.affine.radius_px < 2 || o.features.affine.radius_px > 30) {
    return bad("--calib_affine_radius_px must be in 2..30 px");
  }
  if (!(o.features.affine.min_ncc >= -1.0 && o.features.affine.min_ncc <= 1.0)) {
    return bad("--calib_affine_min_ncc must be in [-1, 1]");
  }
  if (!(o.features.affine.max_scale > 1.0)) return bad("--calib_affine_max_scale must be > 1");
  if (!(o.features.affine_max_shift_px > 0.0)) {
    return bad("--calib_affine_max_shift_px must be > 0");
  }
  if (!(o.solver.pixel_sigma_px > 0.0)) return bad("--calib_pixel_sigma_px must be > 0");
  if (!(o.solver.depth_sigma0_m > 0.0)) return bad("--calib_depth_sigma0_m must be > 0");
  if (!(o.solver.dr_min_sigma_m > 0.0)) return bad("--calib_dr_min_sigma_m must be > 0");
  if (!(o.solver.dr_min_sigma_rad > 0.0)) return bad("--calib_dr_min_sigma_rad must be > 0");
  if (!(o.solver.tilt_min_sigma_rad > 0.0)) return bad("--calib_tilt_min_sigma_rad must be > 0");
  if (!(o.solver.gyro_min_sigma_rad > 0.0)) return bad("--calib_gyro_min_sigma_rad must be > 0");
  if (!(o.solver.reanchor_threshold_s >= 0.0)) {
    return bad("--calib_reanchor_threshold_s must be >= 0");
  }
  if (o.solver.accelerometer_factor) {
    if (!o.solver.estimate_body_tilt) {
      return bad(
          "--calib_accelerometer needs --calib_body_tilt (gravity is measured in the "
          "tilted body frame): for the planar model add --calib_accelerometer=false");
    }
    if (!(o.solver.accel_noise_density > 0.0)) {
      return bad("--calib_accel_noise_density must be > 0");
    }
    if (!(o.solver.accel_bias_rate_sigma_mps2 >= 0.0)) {
      return bad("--calib_accel_bias_rate_sigma_mps2 must be >= 0");
    }
    if (!(o.solver.accel_bias_sigma_mps2 > 0.0)) {
      return bad("--calib_accel_bias_sigma_mps2 must be > 0");
    }
    if (!(o.solver.gravity_mps2 > 9.7 && o.solver.gravity_mps2 < 9.9)) {
      return bad("--calib_gravity_mps2 must be Earth's (9.7-9.9 m/s^2)");
    }
  }
  if (!(o.solver.gyro_rate_sigma_radps >= 0.0)) {
    return bad("--calib_gyro_rate_sigma_radps must be >= 0");
  }
  if (o.solver.dr_speed_sigma_mps < 0.0 || o.solver.dr_yaw_rate_sigma_radps < 0.0 ||
      o.solver.tilt_rate_sigma_radps < 0.0) {
    return bad("noise sigmas (--calib_dr_*_sigma_*, --calib_tilt_rate_sigma_radps) must be >= 0");
  }
  return Status::Ok();
}

// One row per keyframe: the solved planar pose (IMU clock), and with the body-tilt model the
// height above the first keyframe and the body roll and pitch (R = Rz(theta) Ry(pitch) Rx(roll)).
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

}  // namespace

StatusOr<CalibrateSessionSummary> CalibrateSession(const CalibrateSessionOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  if (o.bag_path.empty()) return Status::Error("--bag is required");
  if (o.rig_path.empty()) return Status::Error("--rig is required (the nominal rig YAML)");
  if (o.out_path.empty()) return Status::Error("--out is required (the calibration YAML to write)");
  ROUGHLABEL_RETURN_IF_ERROR(ValidateCalibrateOptions(o));
  CalibrateSessionSummary s;
  s.bag_path = o.bag_path;
  s.rig_path = o.rig_path;
  s.out_path = o.out_path;
  s.trajectory_path =
      o.trajectory_out_path.empty() ? DirOf(o.out_path) + "/trajectory.csv" : o.trajectory_out_path;
  const std::string prefix =
      o.report_out_prefix.empty() ? DirOf(o.out_path) + "/calibration_report" : o.report_out_prefix;
  s.report_txt_path = prefix + ".txt";
  s.report_json_path = prefix + ".json";
  s.keyframes_path = prefix + "_keyframes.csv";

  auto rig_or = io::LoadRig(o.rig_path);
  if (!rig_or.ok()) return rig_or.status().WithContext("--rig " + o.rig_path);
  Rig rig = *rig_or;
  Override(&rig.topics.imu, o.topics_override.imu);
  Override(&rig.topics.odom, o.topics_override.odom);
  Override(&rig.topics.image, o.topics_override.image);
  Override(&rig.topics.depth, o.topics_override.depth);
  Override(&rig.topics.camera_info, o.topics_override.camera_info);
  s.initial_rig = rig;

  ROUGHLABEL_ASSIGN_OR_RETURN(auto bag, io::BagReader::Open(o.bag_path));
  ROUGHLABEL_ASSIGN_OR_RETURN(std::vector<ImuSample> imu, bag->ReadImu(rig.topics.imu));
  ROUGHLABEL_ASSIGN_OR_RETURN(std::vector<SpeedSample> speed, bag->ReadSpeed(rig.topics.odom));
  ROUGHLABEL_ASSIGN_OR_RETURN(auto info, bag->ReadCameraInfo(rig.topics.camera_info));
  if (imu.size() < 2) {
    return Status::Error(o.bag_path + ": topic " + rig.topics.imu +
                         " has fewer than 2 IMU messages; check topics.imu or --topic_imu");
  }
  if (speed.size() < 2) {
    return Status::Error(o.bag_path + ": topic " + rig.topics.odom +
                         " has fewer than 2 odometry messages; check topics.odom or --topic_odom");
  }
  PinholeCamera cam;
  if (info.has_value() && info->P(0, 0) > 0) {
    cam.fx = info->P(0, 0);
    cam.fy = info->P(1, 1);
    cam.cx = info->P(0, 2);
    cam.cy = info->P(1, 2);
    cam.tx = info->P(0, 3);
    cam.ty = info->P(1, 3);
    cam.width = info->width;
    cam.height = info->height;
  } else if (rig.camera.valid()) {
    cam.fx = rig.camera.fx;
    cam.fy = rig.camera.fy;
    cam.cx = rig.camera.cx;
    cam.cy = rig.camera.cy;
    cam.width = rig.camera.width;
    cam.height = rig.camera.height;
  } else {
    return Status::Error(o.bag_path + ": no CameraInfo on " + rig.topics.camera_info +
                         " and the rig's camera: fx..cy are 0; give the intrinsics in the rig");
  }
  const double duration =
      std::min(imu.back().t_s, speed.back().t_s) - std::max(imu.front().t_s, speed.front().t_s);
  s.duration_s = duration;
  if (duration < o.min_duration_s) {
    return Status::Error(o.bag_path + ": the IMU and odometry overlap for only " +
                         Num(duration, 4) + " s; calibration needs at least " +
                         Num(o.min_duration_s, 4) + " s of driving with turns and speed changes");
  }
  double max_speed = 0.0;
  for (const SpeedSample& v : speed) max_speed = std::max(max_speed, std::abs(v.speed_mps));
  if (max_speed < o.min_moving_speed_mps) {
    return Status::Error(o.bag_path + ": the vehicle never moves (largest speed on " +
                         rig.topics.odom + " is " + Num(max_speed, 3) +
                         " m/s): nothing can be calibrated from a standing vehicle");
  }

  // Times relative to the first IMU stamp (ROS stamps ~1.5e9 s would cost the time offset
  // its precision in the Jacobians); added back on output.
  const double t_base = imu.front().t_s;
  const Eigen::Matrix3d robot_from_imu = rig.imu_from_robot.inverse().rotation();
  std::vector<calibration::MotionSample> motion =
      calibration::MotionFromSensors(imu, speed, robot_from_imu);
  for (auto& m : motion) m.t_s -= t_base;
  const calibration::DeadReckoningTable dr(motion);

  // --- Front end. ---
  const auto t_front = std::chrono::steady_clock::now();
  cv::setRNGSeed(1);  // OpenCV's RANSAC draws from theRNG(): same inputs, same tracks
  calibration::FeatureTracker tracker(o.features);
  std::vector<calibration::TrackedFrame> frames;
  std::map<int, calibration::GroundPlaneMeasurement> planes;  // by frame position
  int seen = 0;
  const Status visit = bag->ForEachFrame(
      rig.topics.image, rig.topics.depth,
      [&](const io::ImageFrame& image, const io::ImageFrame* depth) -> Status {
        const int n = seen++;
        if (o.frame_step > 1 && n % o.frame_step != 0) return Status::Ok();
        if (o.max_frames > 0 && static_cast<int>(frames.size()) >= o.max_frames) {
          return Status::Ok();
        }
        const cv::Mat d = depth != nullptr ? depth->image : cv::Mat();
        if (!d.empty()) ++s.frames_with_depth;
        frames.push_back(tracker.Process(image.image, d, image.stamp_s - t_base, image.index));
        if (o.solver.use_ground_plane && !d.empty()) {
          auto g = calibration::FitGroundPlane(d, cam, o.ground);
          if (g.has_value()) planes[static_cast<int>(frames.size()) - 1] = *g;
        }
        return Status::Ok();
      });
  if (!visit.ok()) return visit.WithContext(o.bag_path);
  s.frames = static_cast<int>(frames.size());
  s.front_end = tracker.stats();
  s.tracks = tracker.stats().detected;
  if (frames.size() < 3) {
    return Status::Error(o.bag_path + ": only " + std::to_string(frames.size()) + " images on " +
                         rig.topics.image + "; check topics.image or --topic_image");
  }
  if (s.frames_with_depth == 0) {
    return Status::Error(o.bag_path + ": no depth image pairs with the images on " +
                         rig.topics.depth + "; check topics.depth or --topic_depth");
  }
  // Image-derived yaw increments for the coarse time-offset search.
  std::vector<calibration::ImageYawIncrement> yaw;
  const Eigen::Isometry3d robot_from_cam0 = rig.cam_from_robot.inverse();
  for (size_t i = 0; i + 1 < frames.size(); ++i) {
    Eigen::Isometry3d rel;
    int inliers = 0;
    if (calibration::RelativeCameraPose(frames[i], frames[i + 1], cam, &rel, &inliers)) {
      yaw.push_back({frames[i].stamp_s, frames[i + 1].stamp_s,
                     calibration::RobotYawIncrement(rel.rotation(), robot_from_cam0.rotation())});
    }
  }
  s.image_yaw_samples = static_cast<int>(yaw.size());
  if (!o.debug_yaw_csv_path.empty()) {
    std::ostringstream csv;
    csv << std::setprecision(9) << "t0,t1,image_dyaw,gyro_dyaw\n";
    for (const auto& y : yaw) {
      csv << y.t0_s << "," << y.t1_s << "," << y.dyaw_rad << ","
          << dr.PoseAt(y.t1_s + rig.time_offset_s).theta_rad -
                 dr.PoseAt(y.t0_s + rig.time_offset_s).theta_rad
          << "\n";
    }
    ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(o.debug_yaw_csv_path, csv.str()));
  }
  s.front_end_time_s = Since(t_front);
  if (s.tracks < o.min_tracks) {
    return Status::Error(o.bag_path + ": the images on " + rig.topics.image + " gave only " +
                         std::to_string(s.tracks) +
                         " feature tracks: no texture to calibrate against (or wrong topic)");
  }

  double offset0 = rig.time_offset_s;
  if (o.coarse_time_offset_search) {
    calibration::TimeOffsetSearchOptions so = o.search;
    so.min_offset_s += rig.time_offset_s;
    so.max_offset_s += rig.time_offset_s;
    auto found = calibration::CoarseTimeOffsetSearch(yaw, dr, so);
    if (!found.ok()) return found.status().WithContext(o.bag_path);
    offset0 = found->time_offset_s;
    s.coarse_time_offset_s = found->time_offset_s;
    s.coarse_correlation = found->correlation;
  }

  // --- Keyframes and the problem. ---
  std::vector<double> stamps;
  for (const auto& f : frames) stamps.push_back(f.stamp_s);
  const std::vector<int> kf = calibration::SelectKeyframes(stamps, dr, offset0, o.keyframes);
  s.keyframes = static_cast<int>(kf.size());
  if (s.keyframes < o.min_keyframes) {
    return Status::Error(o.bag_path + ": only " + std::to_string(s.keyframes) +
                         " keyframes (need " + std::to_string(o.min_keyframes) +
                         "): the session is too short or the vehicle hardly moves");
  }
  calibration::CalibrationProblem problem;
  problem.camera = cam;
  problem.motion = motion;
  if (const auto noise = calibration::EstimateSpeedNoise(speed)) {
    s.speed_noise = *noise;
    s.speed_noise_used = o.measure_odometry_noise;
    if (s.speed_noise_used) problem.speed_noise_density = noise->density;
  }
  if (const auto noise = calibration::EstimateGyroNoise(imu)) {
    s.gyro_noise = *noise;
    s.gyro_noise_used =
        o.measure_gyro_noise && o.solver.gyro_rotation_factor && o.solver.estimate_body_tilt;
    if (s.gyro_noise_used) problem.gyro_noise_density = noise->density;
  }
  for (int k : kf) problem.keyframe_stamps_s.push_back(stamps[k]);
  problem.tracks = calibration::TracksAtKeyframes(frames, kf, o.keyframes.max_track_keyframes);
  s.tracks_used = static_cast<int>(problem.tracks.size());
  for (size_t k = 0; k < kf.size(); ++k) {
    auto it = planes.find(kf[k]);
    if (it == planes.end()) continue;
    calibration::GroundPlaneMeasurement g = it->second;
    g.keyframe = static_cast<int>(k);
    problem.ground_planes.push_back(g);
  }
  s.ground_planes = static_cast<int>(problem.ground_planes.size());
  problem.initial_rig = rig;
  problem.initial_rig.time_offset_s = offset0;
  problem.prior_time_offset_s = rig.time_offset_s;
  frames.clear();
  frames.shrink_to_fit();

  auto result = calibration::Calibrate(problem, o.solver);
  if (!result.ok()) return result.status().WithContext(o.bag_path);
  s.result = *result;
  for (auto& p : s.result.keyframe_poses) p.t_s += t_base;

  s.calibrated_rig = rig;
  s.calibrated_rig.cam_from_robot = s.result.cam_from_robot;
  s.calibrated_rig.time_offset_s = s.result.time_offset_s;

  // --- Outputs: everything is formatted first, then each file is written atomically. ---
  for (const std::string& path : {s.out_path, s.trajectory_path, s.report_txt_path}) {
    ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(DirOf(path)));
  }
  std::vector<calibration::MotionSample> motion_abs = motion;
  for (auto& m : motion_abs) m.t_s += t_base;
  const Path trajectory = calibration::CorrectedTrajectory(
      motion_abs, s.result.keyframe_poses, s.result.speed_scale, s.result.gyro_bias_radps);
  s.trajectory_samples = static_cast<int>(trajectory.size());
  s.total_time_s = Since(t_start);
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteTrajectoryCsv(s.trajectory_path, trajectory));
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(s.report_txt_path, FormatCalibrationReport(s)));
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(s.report_json_path, CalibrationReportJson(s)));
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(s.keyframes_path, KeyframeStatesCsv(s.result)));
  ROUGHLABEL_RETURN_IF_ERROR(io::SaveRig(s.calibrated_rig, s.out_path, CalibrationExtraYaml(s)));
  return s;
}

std::string CalibrationExtraYaml(const CalibrateSessionSummary& s) {
  const auto& r = s.result;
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
    y << "  " << p.name << ": "
      << (!std::isfinite(p.posterior_sigma) ? "unknown" : (p.data_determined ? "data" : "prior"))
      << "\n";
  }
  y << "calibration:\n"
    << "  bag: \"" << s.bag_path << "\"\n"
    << "  nominal_rig: \"" << s.rig_path << "\"\n"
    << "  trajectory: \"" << s.trajectory_path << "\"\n"
    << "  speed_scale: " << Num(r.speed_scale) << "\n"
    << "  gyro_bias_radps: " << Num(r.gyro_bias_radps) << "\n"
    << "  coarse_time_offset_s: " << Num(s.coarse_time_offset_s) << "\n"
    << "  reprojection_rms_px: {before: " << Num(r.initial_reprojection_rms_px, 5)
    << ", after: " << Num(r.final_reprojection_rms_px, 5) << "}\n"
    << "  keyframes: " << r.num_keyframes << "\n"
    << "  landmarks: " << r.num_landmarks << "\n";
  return y.str();
}

std::string FormatCalibrationReport(const CalibrateSessionSummary& s) {
  const auto& r = s.result;
  std::ostringstream t;
  t << std::setprecision(6);
  t << "roughlabel calibrate: " << s.bag_path << "\n"
    << "  session        " << s.duration_s << " s, " << s.frames << " images ("
    << s.frames_with_depth << " with depth), " << s.keyframes << " keyframes\n"
    << "  front end      " << s.tracks << " tracks started, " << s.tracks_used
    << " in >= 2 keyframes; rejected: " << s.front_end.rejected_klt << " KLT, "
    << s.front_end.rejected_forward_backward << " forward-backward, " << s.front_end.rejected_ransac
    << " RANSAC; " << s.front_end_time_s << " s\n"
    << "  affine patches " << s.front_end.affine_refined << " positions refined, "
    << s.front_end.affine_failed << " failed (KLT kept; " << s.front_end.affine_outside
    << " outside the image, " << s.front_end.affine_not_converged << " not converged, "
    << s.front_end.affine_low_ncc << " low correlation, " << s.front_end.affine_far_from_klt
    << " far from the KLT, " << s.front_end.affine_no_template << " without a template), "
    << s.front_end.affine_retemplated << " templates re-taken\n"
    << "  coarse offset  " << s.coarse_time_offset_s * 1e3 << " ms (correlation "
    << s.coarse_correlation << ", " << s.image_yaw_samples << " image yaw increments)\n"
    << "  problem        " << r.num_landmarks << " landmarks, " << r.num_observations
    << " observations, " << s.ground_planes << " ground planes, " << r.num_outliers_removed
    << " outliers removed\n"
    << "  reprojection   RMS " << r.initial_reprojection_rms_px << " px before, "
    << r.final_reprojection_rms_px << " px after; depth RMS " << r.initial_depth_rms_m << " m -> "
    << r.final_depth_rms_m << " m\n"
    << "  solver         " << r.iterations << " iterations, " << r.solve_time_s << " s; "
    << r.termination << "\n"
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
    << (s.speed_noise.samples == 0 ? std::string("not measurable (too few moving samples)")
                                   : Num(s.speed_noise.sigma, 4) + " m/s per sample at " +
                                         Num(1.0 / s.speed_noise.sample_period_s, 4) + " Hz (" +
                                         std::to_string(s.speed_noise.samples) + " samples)")
    << (s.speed_noise_used ? "" : "; dead reckoning weighted by --calib_dr_speed_sigma_mps alone")
    << "\n"
    << "  gyro noise     "
    << (s.gyro_noise.samples == 0 ? std::string("not measurable (too few samples)")
                                  : Num(s.gyro_noise.sigma, 4) + " rad/s per sample at " +
                                        Num(1.0 / s.gyro_noise.sample_period_s, 4) + " Hz")
    << (s.gyro_noise_used ? "" : "; not used") << "\n"
    << "  parameter                  value          sigma          prior sigma    verdict\n";
  for (const auto& p : r.parameters) {
    t << "  " << std::left << std::setw(26) << p.name << " " << std::setw(14) << p.value << " "
      << std::setw(14) << p.posterior_sigma << " " << std::setw(14) << p.prior_sigma << " "
      << (!std::isfinite(p.posterior_sigma) ? "unknown" : (p.data_determined ? "data" : "prior"))
      << "\n";
  }
  t << "  outputs        " << s.out_path << ", " << s.trajectory_path << " ("
    << s.trajectory_samples << " samples), " << s.report_json_path << "\n"
    << "  total time     " << s.total_time_s << " s\n";
  return t.str();
}

std::string CalibrationReportJson(const CalibrateSessionSummary& s) {
  const auto& r = s.result;
  nlohmann::json j;
  j["bag"] = s.bag_path;
  j["rig"] = s.rig_path;
  j["out"] = s.out_path;
  j["trajectory"] = s.trajectory_path;
  j["duration_s"] = s.duration_s;
  j["frames"] = s.frames;
  j["frames_with_depth"] = s.frames_with_depth;
  j["keyframes"] = s.keyframes;
  j["tracks"] = s.tracks;
  j["tracks_used"] = s.tracks_used;
  j["rejected"] = {{"klt", s.front_end.rejected_klt},
                   {"forward_backward", s.front_end.rejected_forward_backward},
                   {"ransac", s.front_end.rejected_ransac}};
  j["affine_patches"] = {{"refined", s.front_end.affine_refined},
                         {"failed", s.front_end.affine_failed},
                         {"outside", s.front_end.affine_outside},
                         {"not_converged", s.front_end.affine_not_converged},
                         {"low_ncc", s.front_end.affine_low_ncc},
                         {"far_from_klt", s.front_end.affine_far_from_klt},
                         {"no_template", s.front_end.affine_no_template},
                         {"retemplated", s.front_end.affine_retemplated}};
  j["coarse_time_offset_s"] = s.coarse_time_offset_s;
  j["coarse_correlation"] = s.coarse_correlation;
  j["odometry_speed_noise"] = {{"samples", s.speed_noise.samples}, {"used", s.speed_noise_used}};
  j["odometry_speed_noise"]["sigma_mps"] =
      s.speed_noise.samples > 0 ? nlohmann::json(s.speed_noise.sigma) : nlohmann::json(nullptr);
  j["odometry_speed_noise"]["sample_period_s"] = s.speed_noise.samples > 0
                                                     ? nlohmann::json(s.speed_noise.sample_period_s)
                                                     : nlohmann::json(nullptr);
  j["gyro_noise"] = {{"samples", s.gyro_noise.samples}, {"used", s.gyro_noise_used}};
  j["gyro_noise"]["sigma_radps"] =
      s.gyro_noise.samples > 0 ? nlohmann::json(s.gyro_noise.sigma) : nlohmann::json(nullptr);
  j["landmarks"] = r.num_landmarks;
  j["observations"] = r.num_observations;
  j["ground_planes"] = s.ground_planes;
  j["outliers_removed"] = r.num_outliers_removed;
  j["reprojection_rms_px"] = {{"before", r.initial_reprojection_rms_px},
                              {"after", r.final_reprojection_rms_px}};
  j["depth_rms_m"] = {{"before", r.initial_depth_rms_m}, {"after", r.final_depth_rms_m}};
  j["iterations"] = r.iterations;
  j["solve_time_s"] = r.solve_time_s;
  j["covariance_time_s"] = r.covariance_time_s;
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
    params.push_back(
        {{"name", p.name},
         {"value", p.value},
         {"sigma",
          std::isfinite(p.posterior_sigma) ? nlohmann::json(p.posterior_sigma) : nlohmann::json()},
         {"prior_sigma", p.prior_sigma},
         {"verdict",
          !std::isfinite(p.posterior_sigma) ? "unknown" : (p.data_determined ? "data" : "prior")}});
  }
  j["parameters"] = params;
  return j.dump(2) + "\n";
}

}  // namespace roughlabel::pipeline
