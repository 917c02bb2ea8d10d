// roughlabel calibrate --bag B --rig R --out C.yaml (SPEC §8): per-session calibration of
// cam_from_robot, the time offset and the path. Thin: flags -> options -> pipeline.
#include <iostream>

#include "commands.h"
#include "flags.h"
#include "roughlabel/pipeline/calibrate_session.h"

DEFINE_string(calib_trajectory_out, "",
              "calibrate: corrected trajectory CSV (t,x,y,theta at the IMU stamps); default "
              "<dir of --out>/trajectory.csv.");
DEFINE_string(calib_report_out, "",
              "calibrate: report prefix (.txt and .json); default <dir of --out>/"
              "calibration_report.");
DEFINE_string(calib_loss, "huber", "calibrate: robust loss on visual factors: huber|cauchy|none.");
DEFINE_double(calib_loss_scale, 2.0, "calibrate: robust loss scale (in sigmas).");
DEFINE_double(calib_pixel_sigma_px, 1.0, "calibrate: feature position noise (px).");
DEFINE_double(calib_depth_sigma0_m, 0.02,
              "calibrate: depth factor sigma at zero range (m); sigma = sigma0 + k z^2.");
DEFINE_double(calib_depth_sigma_per_m2, 0.003,
              "calibrate: depth noise grows as sigma0 + k z^2; this is k (1/m).");
DEFINE_bool(calib_ground_plane, false,
            "calibrate: add ground-plane factors from depth (makes the camera height observable "
            "on flat ground).");
DEFINE_bool(calib_translation, true,
            "calibrate: estimate the camera position too (else hold the rig file's).");
DEFINE_bool(calib_speed_scale, true, "calibrate: estimate the odometry speed scale.");
DEFINE_bool(calib_gyro_bias, true, "calibrate: estimate the gyro yaw-rate bias.");
DEFINE_bool(calib_rest_bias, false,
            "calibrate: gyro-bias priors from the samples where the vehicle stands still.");
DEFINE_bool(calib_body_tilt, true,
            "calibrate: estimate per-keyframe body height, roll and pitch (false: planar model).");
DEFINE_double(calib_tilt_prior_sigma_rad, 0.05,
              "calibrate: prior sigma of each keyframe's roll and pitch about level (rad).");
DEFINE_double(calib_min_depth_m, 0.5,
              "calibrate: leave out observations nearer than this at the initial guess (m).");
DEFINE_bool(calib_measure_odometry_noise, true,
            "calibrate: weight the dead reckoning by the odometry's white noise measured from "
            "the bag (false: --calib_dr_speed_sigma_mps alone).");
DEFINE_bool(calib_gyro_rotation, true,
            "calibrate: chain the keyframe attitudes by the gyro's integrated rotation (exact "
            "kinematics; false: first-order roll/pitch increments and the dead-reckoned "
            "heading).");
DEFINE_bool(calib_measure_gyro_noise, true,
            "calibrate: weight the gyro rotation factors by the gyro's white noise measured "
            "from the bag.");
DEFINE_double(calib_gyro_rate_sigma_radps, 0.0003,
              "calibrate: slowly varying gyro rate error (bias drift) in the rotation factors "
              "(rad/s).");
DEFINE_double(calib_gyro_min_sigma_rad, 0.00002,
              "calibrate: floor of the gyro rotation factors' sigma (rad).");
DEFINE_bool(calib_accelerometer, true,
            "calibrate: add the accelerometer factor (IMU preintegration between keyframes, "
            "per-keyframe IMU velocities, a constant accelerometer bias; needs "
            "--calib_body_tilt).");
DEFINE_double(calib_accel_noise_density, 0.002,
              "calibrate: accelerometer white noise (m/s^2 per sqrt(Hz)).");
DEFINE_double(calib_accel_bias_rate_sigma_mps2, 0.002,
              "calibrate: slowly varying accelerometer error (bias drift) in the accelerometer "
              "factors (m/s^2).");
DEFINE_double(calib_accel_bias_sigma_mps2, 0.1,
              "calibrate: zero-mean prior on each axis of the accelerometer bias (m/s^2).");
DEFINE_double(calib_gravity_mps2, 9.81, "calibrate: local gravity (m/s^2).");
DEFINE_double(calib_reanchor_threshold_s, 0.0005,
              "calibrate: solve a second time, with the keyframe variables at stamp + the solved "
              "offset, when it differs from the coarse search's by more than this (s; 0: one "
              "pass).");
DEFINE_double(calib_dr_speed_sigma_mps, 0.01,
              "calibrate: slowly varying odometry speed error (wheel slip), added to the white "
              "noise measured from the bag (m/s).");
DEFINE_double(calib_dr_yaw_rate_sigma_radps, 0.01,
              "calibrate: slowly varying yaw-rate error of the dead reckoning (rad/s).");
DEFINE_double(calib_dr_min_sigma_rad, 0.0005,
              "calibrate: floor of the dead-reckoning factor's heading sigma (rad).");
DEFINE_double(calib_dr_min_sigma_m, 0.002,
              "calibrate: floor of the dead-reckoning factor's translation sigma (m).");
DEFINE_double(calib_height_sigma_m, 0.02,
              "calibrate: body height change between keyframes beyond the climb model (m).");
DEFINE_double(calib_height_sigma_per_m, 0.02,
              "calibrate: ... plus this much per metre driven (m/m).");
DEFINE_double(calib_tilt_rate_sigma_radps, 0.003,
              "calibrate: roll/pitch-rate error integrated between keyframes (rad/s).");
DEFINE_double(calib_tilt_min_sigma_rad, 0.0002,
              "calibrate: floor of the roll/pitch increment sigma between keyframes (rad).");
DEFINE_int32(calib_max_keyframes, 300, "calibrate: cap on keyframes (spread evenly).");
DEFINE_double(calib_keyframe_distance_m, 0.5, "calibrate: new keyframe after this distance.");
DEFINE_int32(calib_max_track_keyframes, 4,
             "calibrate: a landmark lives for at most this many keyframes (KLT drifts; 0 = no "
             "limit).");
DEFINE_int32(calib_max_features, 250, "calibrate: corners tracked per image.");
DEFINE_int32(calib_klt_window_px, 15, "calibrate: Lucas-Kanade window side (px).");
DEFINE_int32(calib_klt_max_iterations, 50, "calibrate: Lucas-Kanade iterations per level.");
DEFINE_double(calib_klt_epsilon_px, 0.001, "calibrate: Lucas-Kanade step that stops a level (px).");
DEFINE_bool(calib_affine_refinement, true,
            "calibrate: refine each tracked position by aligning the feature's first-sight patch "
            "with an affine warp (false: translation-only KLT positions).");
DEFINE_int32(calib_affine_radius_px, 7, "calibrate: affine template half-size (px).");
DEFINE_double(calib_affine_min_ncc, 0.8,
              "calibrate: an affine alignment counts when the patches correlate this well.");
DEFINE_double(calib_affine_max_shift_px, 1.0,
              "calibrate: an affine-refined position further than this from the KLT one is not "
              "used (px).");
DEFINE_double(calib_affine_max_scale, 1.4,
              "calibrate: re-take a feature's template when its patch has scaled this far.");
DEFINE_double(calib_search_range_s, 0.3,
              "calibrate: coarse time-offset search over nominal +- this (s).");
DEFINE_int32(calib_max_frames, 0, "calibrate: use only the first N images (0 = all).");
DEFINE_double(calib_min_duration_s, 8.0, "calibrate: refuse sessions shorter than this (s).");
DEFINE_double(calib_function_tolerance, 1e-8, "calibrate: Ceres function tolerance.");
DEFINE_int32(calib_max_iterations, 100, "calibrate: Ceres iteration cap per solve.");
DEFINE_bool(calib_verbose, false, "calibrate: print the solver's progress.");
DEFINE_string(calib_debug_yaw_csv, "",
              "calibrate: write image vs gyro yaw increments (diagnostics) to this CSV.");

namespace roughlabel::apps {

int RunCalibrate(const Args& args) {
  if (!args.empty()) return Fail("calibrate", "unexpected argument '" + args[0] + "'");
  pipeline::CalibrateSessionOptions o;
  o.bag_path = FLAGS_bag;
  o.rig_path = FLAGS_rig;
  o.out_path = FLAGS_out;
  o.trajectory_out_path = FLAGS_calib_trajectory_out;
  o.report_out_prefix = FLAGS_calib_report_out;
  o.topics_override = {FLAGS_topic_imu, FLAGS_topic_odom, FLAGS_topic_image, FLAGS_topic_depth,
                       FLAGS_topic_camera_info};
  if (FLAGS_calib_loss == "huber") {
    o.solver.loss = calibration::RobustLoss::kHuber;
  } else if (FLAGS_calib_loss == "cauchy") {
    o.solver.loss = calibration::RobustLoss::kCauchy;
  } else if (FLAGS_calib_loss == "none") {
    o.solver.loss = calibration::RobustLoss::kNone;
  } else {
    return Fail("calibrate",
                "--calib_loss must be huber, cauchy or none, not '" + FLAGS_calib_loss + "'");
  }
  o.solver.loss_scale = FLAGS_calib_loss_scale;
  o.solver.pixel_sigma_px = FLAGS_calib_pixel_sigma_px;
  o.solver.depth_sigma_per_m2 = FLAGS_calib_depth_sigma_per_m2;
  o.solver.use_ground_plane = FLAGS_calib_ground_plane;
  o.solver.estimate_translation = FLAGS_calib_translation;
  o.solver.estimate_speed_scale = FLAGS_calib_speed_scale;
  o.solver.estimate_gyro_bias = FLAGS_calib_gyro_bias;
  o.solver.estimate_body_tilt = FLAGS_calib_body_tilt;
  o.solver.rest_bias_prior = FLAGS_calib_rest_bias;
  o.solver.tilt_prior_sigma_rad = FLAGS_calib_tilt_prior_sigma_rad;
  o.solver.tilt_rate_sigma_radps = FLAGS_calib_tilt_rate_sigma_radps;
  o.solver.tilt_min_sigma_rad = FLAGS_calib_tilt_min_sigma_rad;
  o.solver.height_sigma_m = FLAGS_calib_height_sigma_m;
  o.solver.min_initial_depth_m = FLAGS_calib_min_depth_m;
  o.solver.dr_min_sigma_m = FLAGS_calib_dr_min_sigma_m;
  o.solver.depth_sigma0_m = FLAGS_calib_depth_sigma0_m;
  o.solver.dr_speed_sigma_mps = FLAGS_calib_dr_speed_sigma_mps;
  o.measure_odometry_noise = FLAGS_calib_measure_odometry_noise;
  o.measure_gyro_noise = FLAGS_calib_measure_gyro_noise;
  o.solver.gyro_rotation_factor = FLAGS_calib_gyro_rotation;
  o.solver.gyro_rate_sigma_radps = FLAGS_calib_gyro_rate_sigma_radps;
  o.solver.gyro_min_sigma_rad = FLAGS_calib_gyro_min_sigma_rad;
  o.solver.accelerometer_factor = FLAGS_calib_accelerometer;
  o.solver.accel_noise_density = FLAGS_calib_accel_noise_density;
  o.solver.accel_bias_rate_sigma_mps2 = FLAGS_calib_accel_bias_rate_sigma_mps2;
  o.solver.accel_bias_sigma_mps2 = FLAGS_calib_accel_bias_sigma_mps2;
  o.solver.gravity_mps2 = FLAGS_calib_gravity_mps2;
  o.solver.reanchor_threshold_s = FLAGS_calib_reanchor_threshold_s;
  o.solver.dr_yaw_rate_sigma_radps = FLAGS_calib_dr_yaw_rate_sigma_radps;
  o.solver.dr_min_sigma_rad = FLAGS_calib_dr_min_sigma_rad;
  o.solver.height_sigma_per_m = FLAGS_calib_height_sigma_per_m;
  o.solver.ceres.num_threads = FLAGS_threads <= 0 ? 2 : FLAGS_threads;
  o.solver.ceres.minimizer_progress_to_stdout = FLAGS_calib_verbose;
  o.solver.ceres.function_tolerance = FLAGS_calib_function_tolerance;
  o.solver.ceres.max_num_iterations = FLAGS_calib_max_iterations;
  o.keyframes.max_keyframes = FLAGS_calib_max_keyframes;
  o.keyframes.min_distance_m = FLAGS_calib_keyframe_distance_m;
  o.keyframes.max_track_keyframes = FLAGS_calib_max_track_keyframes;
  o.features.max_features = FLAGS_calib_max_features;
  o.features.window_px = FLAGS_calib_klt_window_px;
  o.features.klt_max_iterations = FLAGS_calib_klt_max_iterations;
  o.features.klt_epsilon_px = FLAGS_calib_klt_epsilon_px;
  o.features.affine_refinement = FLAGS_calib_affine_refinement;
  o.features.affine.radius_px = FLAGS_calib_affine_radius_px;
  o.features.affine.min_ncc = FLAGS_calib_affine_min_ncc;
  o.features.affine.max_scale = FLAGS_calib_affine_max_scale;
  o.features.affine_max_shift_px = FLAGS_calib_affine_max_shift_px;
  o.search.min_offset_s = -FLAGS_calib_search_range_s;
  o.search.max_offset_s = FLAGS_calib_search_range_s;
  o.max_frames = FLAGS_calib_max_frames;
  o.debug_yaw_csv_path = FLAGS_calib_debug_yaw_csv;
  o.min_duration_s = FLAGS_calib_min_duration_s;
  auto summary = pipeline::CalibrateSession(o);
  if (!summary.ok()) return Fail("calibrate", summary.status().message());
  if (FLAGS_json) {
    std::cout << pipeline::CalibrationReportJson(*summary);
  } else {
    std::cout << pipeline::FormatCalibrationReport(*summary);
  }
  return 0;
}

}  // namespace roughlabel::apps
