// roughlabel calibrate --bag B --rig R --out C.yaml (SPEC §8): per-session calibration of
// cam_from_robot, the time offset and the path. Thin: flags -> CalibrateSessionOptions ->
// pipeline::CalibrateSession. Every default is CalibrateSessionOptions' (option_flags.h).
#include <gflags/gflags.h>

#include <iostream>
#include <map>

#include "command_options.h"
#include "commands.h"
#include "flags.h"
#include "option_flags.h"
#include "roughlabel/core/options_check.h"
#include "roughlabel/pipeline/calibrate_session.h"

namespace {
const roughlabel::pipeline::CalibrateSessionOptions kDefaults;
}  // namespace

// (gflags type, flag, CalibrateSessionOptions field, help)
#define CALIBRATE_FLAGS(X)                                                                         \
  X(string, calib_trajectory_out, trajectory_out_path,                                             \
    "calibrate: corrected trajectory CSV (t,x,y,theta at the IMU stamps); default <dir of "        \
    "--out>/trajectory.csv.")                                                                      \
  X(string, calib_report_out, report_out_prefix,                                                   \
    "calibrate: report prefix (.txt and .json); default <dir of --out>/calibration_report.")       \
  X(double, calib_loss_scale, solver.loss_scale, "calibrate: robust loss scale (in sigmas).")      \
  X(double, calib_pixel_sigma_px, solver.pixel_sigma_px,                                           \
    "calibrate: feature position noise (px).")                                                     \
  X(double, calib_depth_sigma0_m, solver.depth_sigma0_m,                                           \
    "calibrate: depth factor sigma at zero range (m); sigma = sigma0 + k z^2.")                    \
  X(double, calib_depth_sigma_per_m2, solver.depth_sigma_per_m2,                                   \
    "calibrate: depth noise grows as sigma0 + k z^2; this is k (1/m).")                            \
  X(bool, calib_ground_plane, solver.use_ground_plane,                                             \
    "calibrate: add ground-plane factors from depth (makes the camera height observable on flat "  \
    "ground).")                                                                                    \
  X(bool, calib_translation, solver.estimate_translation,                                          \
    "calibrate: estimate the camera position too (else hold the rig file's).")                     \
  X(bool, calib_speed_scale, solver.estimate_speed_scale,                                          \
    "calibrate: estimate the odometry speed scale.")                                               \
  X(bool, calib_gyro_bias, solver.estimate_gyro_bias,                                              \
    "calibrate: estimate the gyro yaw-rate bias.")                                                 \
  X(bool, calib_rest_bias, solver.rest_bias_prior,                                                 \
    "calibrate: gyro-bias priors from the samples where the vehicle stands still.")                \
  X(bool, calib_body_tilt, solver.estimate_body_tilt,                                              \
    "calibrate: estimate per-keyframe body height, roll and pitch (false: planar model).")         \
  X(double, calib_tilt_prior_sigma_rad, solver.tilt_prior_sigma_rad,                               \
    "calibrate: prior sigma of each keyframe's roll and pitch about level (rad).")                 \
  X(double, calib_min_depth_m, solver.min_initial_depth_m,                                         \
    "calibrate: leave out observations nearer than this at the initial guess (m).")                \
  X(bool, calib_measure_odometry_noise, front_end.use_measured_speed_noise,                        \
    "calibrate: weight the dead reckoning by the odometry's white noise measured from the bag "    \
    "(false: --calib_dr_speed_sigma_mps alone).")                                                  \
  X(bool, calib_gyro_rotation, solver.gyro_rotation_factor,                                        \
    "calibrate: chain the keyframe attitudes by the gyro's integrated rotation (exact "            \
    "kinematics; false: first-order roll/pitch increments and the dead-reckoned heading).")        \
  X(bool, calib_measure_gyro_noise, front_end.use_measured_gyro_noise,                             \
    "calibrate: weight the gyro rotation factors by the gyro's white noise measured from the "     \
    "bag.")                                                                                        \
  X(double, calib_gyro_rate_sigma_radps, solver.gyro_rate_sigma_radps,                             \
    "calibrate: slowly varying gyro rate error (bias drift) in the rotation factors (rad/s).")     \
  X(double, calib_gyro_min_sigma_rad, solver.gyro_min_sigma_rad,                                   \
    "calibrate: floor of the gyro rotation factors' sigma (rad).")                                 \
  X(bool, calib_accelerometer, solver.accelerometer_factor,                                        \
    "calibrate: add the accelerometer factor (IMU preintegration between keyframes, per-keyframe " \
    "IMU velocities, a constant accelerometer bias; needs --calib_body_tilt).")                    \
  X(double, calib_accel_noise_density, solver.accel_noise_density,                                 \
    "calibrate: accelerometer white noise (m/s^2 per sqrt(Hz)).")                                  \
  X(double, calib_accel_bias_rate_sigma_mps2, solver.accel_bias_rate_sigma_mps2,                   \
    "calibrate: slowly varying accelerometer error (bias drift) in the accelerometer factors "     \
    "(m/s^2).")                                                                                    \
  X(double, calib_accel_bias_sigma_mps2, solver.accel_bias_sigma_mps2,                             \
    "calibrate: zero-mean prior on each axis of the accelerometer bias (m/s^2).")                  \
  X(double, calib_gravity_mps2, solver.gravity_mps2, "calibrate: local gravity (m/s^2).")          \
  X(double, calib_reanchor_threshold_s, solver.reanchor_threshold_s,                               \
    "calibrate: solve a second time, with the keyframe variables at stamp + the solved offset, "   \
    "when it differs from the coarse search's by more than this (s; 0: one pass).")                \
  X(double, calib_dr_speed_sigma_mps, solver.dr_speed_sigma_mps,                                   \
    "calibrate: slowly varying odometry speed error (wheel slip), added to the white noise "       \
    "measured from the bag (m/s).")                                                                \
  X(double, calib_dr_yaw_rate_sigma_radps, solver.dr_yaw_rate_sigma_radps,                         \
    "calibrate: slowly varying yaw-rate error of the dead reckoning (rad/s).")                     \
  X(double, calib_dr_min_sigma_rad, solver.dr_min_sigma_rad,                                       \
    "calibrate: floor of the dead-reckoning factor's heading sigma (rad).")                        \
  X(double, calib_dr_min_sigma_m, solver.dr_min_sigma_m,                                           \
    "calibrate: floor of the dead-reckoning factor's translation sigma (m).")                      \
  X(double, calib_height_sigma_m, solver.height_sigma_m,                                           \
    "calibrate: body height change between keyframes beyond the climb model (m).")                 \
  X(double, calib_height_sigma_per_m, solver.height_sigma_per_m,                                   \
    "calibrate: ... plus this much per metre driven (m/m).")                                       \
  X(double, calib_tilt_rate_sigma_radps, solver.tilt_rate_sigma_radps,                             \
    "calibrate: roll/pitch-rate error integrated between keyframes (rad/s).")                      \
  X(double, calib_tilt_min_sigma_rad, solver.tilt_min_sigma_rad,                                   \
    "calibrate: floor of the roll/pitch increment sigma between keyframes (rad).")                 \
  X(int32, calib_max_keyframes, front_end.keyframes.max_keyframes,                                 \
    "calibrate: cap on keyframes (spread evenly).")                                                \
  X(double, calib_keyframe_distance_m, front_end.keyframes.min_distance_m,                         \
    "calibrate: new keyframe after this distance.")                                                \
  X(int32, calib_max_track_keyframes, front_end.keyframes.max_track_keyframes,                     \
    "calibrate: a landmark lives for at most this many keyframes (KLT drifts; 0 = no limit).")     \
  X(int32, calib_max_features, front_end.features.max_features,                                    \
    "calibrate: corners tracked per image.")                                                       \
  X(int32, calib_klt_window_px, front_end.features.window_px,                                      \
    "calibrate: Lucas-Kanade window side (px).")                                                   \
  X(int32, calib_klt_max_iterations, front_end.features.klt_max_iterations,                        \
    "calibrate: Lucas-Kanade iterations per level.")                                               \
  X(double, calib_klt_epsilon_px, front_end.features.klt_epsilon_px,                               \
    "calibrate: Lucas-Kanade step that stops a level (px).")                                       \
  X(bool, calib_affine_refinement, front_end.features.affine_refinement,                           \
    "calibrate: refine each tracked position by aligning the feature's first-sight patch with an " \
    "affine warp (false: translation-only KLT positions).")                                        \
  X(int32, calib_affine_radius_px, front_end.features.affine.radius_px,                            \
    "calibrate: affine template half-size (px).")                                                  \
  X(double, calib_affine_min_ncc, front_end.features.affine.min_ncc,                               \
    "calibrate: an affine alignment counts when the patches correlate this well.")                 \
  X(double, calib_affine_max_shift_px, front_end.features.affine_max_shift_px,                     \
    "calibrate: an affine-refined position further than this from the KLT one is not used (px).")  \
  X(double, calib_affine_max_scale, front_end.features.affine.max_scale,                           \
    "calibrate: re-take a feature's template when its patch has scaled this far.")                 \
  X(int32, calib_max_frames, front_end.max_frames,                                                 \
    "calibrate: use only the first N images (0 = all).")                                           \
  X(double, calib_min_duration_s, front_end.min_duration_s,                                        \
    "calibrate: refuse sessions shorter than this (s).")                                           \
  X(bool, calib_shared_frame_carry, solver.shared_frame_carry,                                     \
    "calibrate: differentiate each frame's carried pose once per evaluation, not per "             \
    "observation (false: the all-in-one autodiff factors, same maths; the benchmark baseline).")   \
  X(double, calib_function_tolerance, solver.ceres.function_tolerance,                             \
    "calibrate: Ceres function tolerance.")                                                        \
  X(int32, calib_max_iterations, solver.ceres.max_num_iterations,                                  \
    "calibrate: Ceres iteration cap per solve.")                                                   \
  X(double, calib_max_stamp_gap_s, streams.max_gap_s,                                              \
    "calibrate: refuse an IMU or odometry stamp gap longer than this (s).")                        \
  X(double, calib_max_non_finite_fraction, streams.max_non_finite_fraction,                        \
    "calibrate: refuse a stream with more than this fraction of NaN/inf samples.")                 \
  X(double, calib_max_imu_tilt_deg, imu_mounting.max_angle_deg,                                    \
    "calibrate: refuse when the IMU's mean specific force is further than this from robot +z.")    \
  X(double, calib_max_rotation_prior_sigmas, verdict.max_rotation_prior_sigmas,                    \
    "calibrate: fail when the camera rotation moves more than this many rig prior sigmas.")        \
  X(double, calib_max_translation_prior_sigmas, verdict.max_translation_prior_sigmas,              \
    "calibrate: fail when the camera position moves more than this many rig prior sigmas.")        \
  X(double, calib_max_reprojection_rms_px, verdict.max_reprojection_rms_px,                        \
    "calibrate: fail when the reprojection RMS after the solve exceeds this (px).")                \
  X(bool, calib_verbose, solver.ceres.minimizer_progress_to_stdout,                                \
    "calibrate: print the solver's progress.")                                                     \
  X(string, calib_debug_yaw_csv, debug_yaw_csv_path,                                               \
    "calibrate: write image vs gyro yaw increments (diagnostics) to this CSV.")

CALIBRATE_FLAGS(ROUGHLABEL_DEFINE_FLAG)
DEFINE_string(calib_loss, roughlabel::calibration::RobustLossName(kDefaults.solver.loss).c_str(),
              "calibrate: robust loss on visual factors: huber|cauchy|none.");
DEFINE_string(calib_linear_solver,
              roughlabel::calibration::LinearSolverName(kDefaults.solver.ceres).c_str(),
              "calibrate: Ceres linear solver: sparse_schur|dense_schur|iterative_schur.");
DEFINE_double(calib_search_range_s, kDefaults.front_end.search.max_offset_s,
              "calibrate: coarse time-offset search over nominal +- this (s).");

namespace roughlabel::apps {

const FieldFlags& CalibrateFieldFlags() {
  static const FieldFlags fields = {CALIBRATE_FLAGS(ROUGHLABEL_FIELD_FLAG){"bag_path", "bag"},
                                    {"rig_path", "rig"},
                                    {"out_path", "out"},
                                    {"solver.loss", "calib_loss"},
                                    {"solver.linear_solver", "calib_linear_solver"},
                                    {"front_end.search.min_offset_s", "calib_search_range_s"},
                                    {"front_end.search.max_offset_s", "calib_search_range_s"},
                                    {"solver.ceres.num_threads", "threads"}};
  return fields;
}

StatusOr<pipeline::CalibrateSessionOptions> CalibrateOptionsFromFlags() {
  pipeline::CalibrateSessionOptions options;
  options.bag_path = FLAGS_bag;
  options.rig_path = FLAGS_rig;
  options.out_path = FLAGS_out;
  options.topics_override = TopicOverrideFlags();
  CALIBRATE_FLAGS(ROUGHLABEL_SET_FIELD)
  const auto loss = calibration::ParseRobustLoss(FLAGS_calib_loss);
  if (!loss.ok()) {
    return Status::Error(
        WithFlagNames(InField("solver", loss.status()).message(), CalibrateFieldFlags()));
  }
  options.solver.loss = *loss;
  const Status solver =
      calibration::SetLinearSolver(FLAGS_calib_linear_solver, &options.solver.ceres);
  if (!solver.ok()) {
    return Status::Error(WithFlagNames(InField("solver", solver).message(), CalibrateFieldFlags()));
  }
  if (FlagGiven("calib_search_range_s")) {
    if (!InRange(FLAGS_calib_search_range_s, 0.0, 3600.0)) {
      return Status::Error("--calib_search_range_s must be in [0, 3600] s (got " +
                           std::to_string(FLAGS_calib_search_range_s) + ")");
    }
    options.front_end.search.min_offset_s = -FLAGS_calib_search_range_s;
    options.front_end.search.max_offset_s = FLAGS_calib_search_range_s;
  }
  options.solver.ceres.num_threads = ThreadsFlag(options.solver.ceres.num_threads);
  return options;
}

std::map<std::string, std::string> CalibrateIdentityFlags() {
  std::map<std::string, std::string> out;
  std::vector<gflags::CommandLineFlagInfo> all;
  gflags::GetAllFlags(&all);
  for (const auto& f : all) {
    // Diagnostics and output paths change no calibrated number.
    if (f.name == "calib_verbose" || f.name == "calib_debug_yaw_csv" ||
        f.name == "calib_trajectory_out" || f.name == "calib_report_out") {
      continue;
    }
    if (f.filename.find("calibrate_command.cc") != std::string::npos ||
        f.name.rfind("topic_", 0) == 0) {
      out[f.name] = f.current_value;
    }
  }
  return out;
}

int RunCalibrate(const Args& args) {
  if (!args.empty()) return Fail("calibrate", "unexpected argument '" + args[0] + "'");
  auto options = CalibrateOptionsFromFlags();
  if (!options.ok()) return Fail("calibrate", options.status().message());
  auto summary = pipeline::CalibrateSession(*options);
  if (!summary.ok()) {
    return Fail("calibrate", WithFlagNames(summary.status().message(), CalibrateFieldFlags()));
  }
  std::cout << (FLAGS_json ? pipeline::CalibrationReportJson(*summary)
                           : pipeline::FormatCalibrationReport(*summary));
  return 0;
}

}  // namespace roughlabel::apps
