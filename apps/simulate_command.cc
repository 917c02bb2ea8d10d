// roughlabel simulate --out DIR [--seed S --duration_s D ...]: a synthetic session (SPEC §11).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <thread>

#include "commands.h"
#include "flags.h"
#include "roughlabel/pipeline/simulate_session.h"

DEFINE_double(duration_s, 20.0, "simulate: recorded length of the drive (s).");
DEFINE_double(time_offset_s, 0.03,
              "simulate: true camera-IMU time offset, t_imu = t_cam + offset (SPEC §1).");
DEFINE_double(rest_s, 1.0, "simulate: standing still at the start (s).");
DEFINE_double(min_speed_kmh, 10.0, "simulate: slowest speed target (km/h).");
DEFINE_double(max_speed_kmh, 40.0, "simulate: fastest speed target (km/h).");
DEFINE_double(max_accel_mps2, 1.5, "simulate: largest acceleration (m/s^2).");
DEFINE_double(max_brake_mps2, 2.5, "simulate: largest braking deceleration (m/s^2).");
DEFINE_double(max_curvature_per_m, 0.04, "simulate: sharpest turn (1/m).");
DEFINE_double(imu_accel_noise_mps2, 0.02, "simulate: accelerometer white noise per sample.");
DEFINE_double(imu_gyro_noise_radps, 0.002, "simulate: gyro white noise per sample.");
DEFINE_double(imu_accel_bias_mps2, 0.03, "simulate: accelerometer bias per axis (1 sigma).");
DEFINE_double(imu_gyro_bias_radps, 0.001, "simulate: gyro bias per axis (1 sigma).");
DEFINE_double(odom_speed_noise_mps, 0.05, "simulate: odometry speed noise (1 sigma).");
DEFINE_double(odom_scale_error, 0.02, "simulate: odometry speed scale error (fraction).");
DEFINE_int32(camera_width, 1024, "simulate: image width (px).");
DEFINE_int32(camera_height, 544, "simulate: image height (px).");
DEFINE_double(camera_fx, 600.0, "simulate: focal length x (px).");
DEFINE_double(camera_fy, 600.0, "simulate: focal length y (px).");
DEFINE_double(camera_cx, -1.0, "simulate: principal point x (px); < 0 = (width - 1) / 2.");
DEFINE_double(camera_cy, -1.0, "simulate: principal point y (px); < 0 = (height - 1) / 2.");
DEFINE_double(camera_x_m, 0.3, "simulate: true camera position in the robot frame, x (m).");
DEFINE_double(camera_y_m, 0.0, "simulate: ... y (m).");
DEFINE_double(camera_z_m, -0.1, "simulate: ... z (m; the robot origin is 2 m above ground).");
DEFINE_double(camera_pitch_deg, 12.0, "simulate: true camera pitch, down positive (deg).");
DEFINE_double(camera_roll_deg, 0.0, "simulate: true camera roll (deg).");
DEFINE_double(camera_yaw_deg, 0.0, "simulate: true camera yaw, left positive (deg).");
DEFINE_double(imu_x_m, 0.0, "simulate: true IMU position in the robot frame, x (m).");
DEFINE_double(imu_y_m, 0.0, "simulate: ... y (m).");
DEFINE_double(imu_z_m, 0.0, "simulate: ... z (m).");
DEFINE_double(imu_roll_deg, 0.0, "simulate: true IMU axes relative to the robot's: roll (deg).");
DEFINE_double(imu_pitch_deg, 0.0, "simulate: ... pitch (deg).");
DEFINE_double(imu_yaw_deg, 0.0, "simulate: ... yaw (deg).");
DEFINE_double(camera_jitter_s, 0.001, "simulate: capture-interval jitter (1 sigma, s).");
DEFINE_double(drop_probability, 0.01, "simulate: chance that a camera frame is dropped.");
DEFINE_double(depth_disparity_noise_px, 0.15,
              "simulate: stereo disparity noise; depth sigma = z^2 sigma_d / (f B), B = 0.21 m.");
DEFINE_double(depth_max_range_m, 40.0, "simulate: depth beyond this is invalid (NaN).");
DEFINE_double(perturb_rotation_deg, 2.0,
              "simulate: rig_nominal.yaml's cam_from_robot is rotated this much from the truth.");
DEFINE_double(perturb_translation_m, 0.05,
              "simulate: ... and shifted this much (random directions from --seed).");
DEFINE_double(world_cell_m, 0.05, "simulate: height-map resolution near the path (m).");
DEFINE_double(world_margin_m, 35.0,
              "simulate: the fine height map covers this distance either side of the path (m).");
DEFINE_double(hill_amplitude_m, 1.2, "simulate: amplitude of the low-frequency hills (m).");
DEFINE_int32(render_supersample, 1,
             "simulate: colour from N x N samples per pixel (1: the pixel centre only, which "
             "aliases texture finer than a pixel).");
DEFINE_double(roughness_scale, 1.0,
              "simulate: multiplies every surface's grain and relief amplitude.");
DEFINE_string(image_encoding, "rgb8",
              "simulate: rgb8 (sensor_msgs/Image) or jpeg / png (CompressedImage).");
DEFINE_int32(truth_label_rows, 300,
             "simulate: rows from the bottom covered by truth/terrain_p2p_class (SPEC §6).");
DEFINE_double(truth_p2p_radius_m, 0.2, "simulate: radius of the true point-to-plane roughness.");
DEFINE_string(truth_p2p_source, "heightmap",
              "simulate: true p2p roughness from the noise-free 'heightmap' (fast) or from "
              "each frame's noise-free 'depth' (SPEC §7 as label --p2p would; slow).");
DEFINE_double(start_time_s, 1500000000.0, "simulate: IMU-clock time of the session start (s).");
DEFINE_bool(overwrite, false, "simulate: replace an existing DIR/session.bag.");

namespace roughlabel::apps {

int RunSimulate(const Args& args) {
  if (!args.empty())
    return Fail("simulate", "unexpected argument '" + args[0] + "'; use --out DIR");
  if (FLAGS_out.empty()) return Fail("simulate", "--out DIR is required");
  pipeline::SimulationOptions o;
  o.out_dir = FLAGS_out;
  if (FLAGS_seed < 0) return Fail("simulate", "--seed must be >= 0");
  o.sim.seed = static_cast<uint64_t>(FLAGS_seed);
  o.sim.drive.duration_s = FLAGS_duration_s;
  o.sim.drive.rest_s = FLAGS_rest_s;
  o.sim.drive.min_speed_mps = FLAGS_min_speed_kmh / 3.6;
  o.sim.drive.max_speed_mps = FLAGS_max_speed_kmh / 3.6;
  o.sim.drive.max_accel_mps2 = FLAGS_max_accel_mps2;
  o.sim.drive.max_brake_mps2 = FLAGS_max_brake_mps2;
  o.sim.drive.max_curvature_per_m = FLAGS_max_curvature_per_m;
  o.sim.imu.accel_noise_mps2 = FLAGS_imu_accel_noise_mps2;
  o.sim.imu.gyro_noise_radps = FLAGS_imu_gyro_noise_radps;
  o.sim.imu.accel_bias_mps2 = FLAGS_imu_accel_bias_mps2;
  o.sim.imu.gyro_bias_radps = FLAGS_imu_gyro_bias_radps;
  o.sim.odometry.speed_noise_mps = FLAGS_odom_speed_noise_mps;
  o.sim.odometry.scale_error = FLAGS_odom_scale_error;
  o.sim.camera.width = FLAGS_camera_width;
  o.sim.camera.height = FLAGS_camera_height;
  o.sim.camera.fx = FLAGS_camera_fx;
  o.sim.camera.fy = FLAGS_camera_fy;
  o.sim.camera.cx = FLAGS_camera_cx >= 0.0 ? FLAGS_camera_cx : (FLAGS_camera_width - 1) / 2.0;
  o.sim.camera.cy = FLAGS_camera_cy >= 0.0 ? FLAGS_camera_cy : (FLAGS_camera_height - 1) / 2.0;
  const double deg = M_PI / 180.0;
  o.sim.cam_from_robot = sim::CamFromRobotMount(
      Eigen::Vector3d(FLAGS_camera_x_m, FLAGS_camera_y_m, FLAGS_camera_z_m),
      FLAGS_camera_roll_deg * deg, FLAGS_camera_pitch_deg * deg, FLAGS_camera_yaw_deg * deg);
  Eigen::Isometry3d robot_from_imu = Eigen::Isometry3d::Identity();
  robot_from_imu.linear() = sim::RotationFromEuler(
      FLAGS_imu_yaw_deg * deg, FLAGS_imu_pitch_deg * deg, FLAGS_imu_roll_deg * deg);
  robot_from_imu.translation() = Eigen::Vector3d(FLAGS_imu_x_m, FLAGS_imu_y_m, FLAGS_imu_z_m);
  o.sim.imu_from_robot = robot_from_imu.inverse();
  o.sim.camera_timing.time_offset_s = FLAGS_time_offset_s;
  o.sim.camera_timing.jitter_s = FLAGS_camera_jitter_s;
  o.sim.camera_timing.drop_probability = FLAGS_drop_probability;
  o.sim.depth.disparity_noise_px = FLAGS_depth_disparity_noise_px;
  o.sim.depth.max_range_m = FLAGS_depth_max_range_m;
  o.sim.perturb_rotation_rad = FLAGS_perturb_rotation_deg * M_PI / 180.0;
  o.sim.perturb_translation_m = FLAGS_perturb_translation_m;
  o.sim.world.cell_m = FLAGS_world_cell_m;
  o.sim.world.hill_amplitude_m = FLAGS_hill_amplitude_m;
  o.sim.world.margin_m = FLAGS_world_margin_m;
  if (FLAGS_roughness_scale < 0.0) return Fail("simulate", "--roughness_scale must be >= 0");
  sim::WorldOptions& w = o.sim.world;
  for (double* a : {&w.trail_amplitude_m, &w.gravel_amplitude_m, &w.ruts_amplitude_m,
                    &w.rut_depth_m, &w.rocks_amplitude_m, &w.grass_amplitude_m, &w.trail_relief_m,
                    &w.patch_relief_m, &w.grass_relief_m}) {
    *a *= FLAGS_roughness_scale;
  }
  o.sim.label_rows = FLAGS_truth_label_rows;
  o.sim.truth_radius_m = FLAGS_truth_p2p_radius_m;
  if (FLAGS_render_supersample < 1 || FLAGS_render_supersample > 8) {
    return Fail("simulate", "--render_supersample must be in 1..8, got " +
                                std::to_string(FLAGS_render_supersample));
  }
  o.sim.render.supersample = FLAGS_render_supersample;
  o.sim.render.threads = FLAGS_threads > 0
                             ? FLAGS_threads
                             : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  o.image_encoding = FLAGS_image_encoding;
  o.start_time_s = FLAGS_start_time_s;
  o.overwrite = FLAGS_overwrite;
  o.truth_p2p_source = FLAGS_truth_p2p_source;
  if (!FLAGS_topic_imu.empty()) o.topics.imu = FLAGS_topic_imu;
  if (!FLAGS_topic_odom.empty()) o.topics.odom = FLAGS_topic_odom;
  if (!FLAGS_topic_image.empty()) o.topics.image = FLAGS_topic_image;
  if (!FLAGS_topic_depth.empty()) o.topics.depth = FLAGS_topic_depth;
  if (!FLAGS_topic_camera_info.empty()) o.topics.camera_info = FLAGS_topic_camera_info;
  const auto summary = pipeline::SimulateSession(o);
  if (!summary.ok()) return Fail("simulate", summary.status().message());
  std::cout << pipeline::FormatSimulationSummary(*summary);
  return 0;
}

}  // namespace roughlabel::apps
