// roughlabel simulate --out DIR [--seed S --duration_s D ...]: a synthetic session (SPEC §11).
// Thin: flags -> pipeline::SimulationOptions -> pipeline::SimulateSession. Every default is
// SimulationOptions' (option_flags.h).
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "command_options.h"
#include "commands.h"
#include "flags.h"
#include "option_flags.h"
#include "roughlabel/core/options_check.h"
#include "roughlabel/core/version.h"
#include "roughlabel/geometry/lens_distortion.h"
#include "roughlabel/io/session_inputs.h"
#include "roughlabel/pipeline/simulate_session.h"
#include "roughlabel/sim/simulator.h"

namespace {
const roughlabel::pipeline::SimulationOptions kDefaults;
}  // namespace

// (gflags type, flag, SimulationOptions field, help)
#define SIMULATE_FLAGS(X)                                                                         \
  X(double, duration_s, sim.drive.duration_s, "simulate: recorded length of the drive (s).")      \
  X(double, time_offset_s, sim.camera_timing.time_offset_s,                                       \
    "simulate: true camera-IMU time offset, t_imu = t_cam + offset (SPEC §1).")                   \
  X(double, rest_s, sim.drive.rest_s, "simulate: standing still at the start (s).")               \
  X(double, max_accel_mps2, sim.drive.max_accel_mps2, "simulate: largest acceleration (m/s^2).")  \
  X(double, max_brake_mps2, sim.drive.max_brake_mps2,                                             \
    "simulate: largest braking deceleration (m/s^2).")                                            \
  X(double, max_curvature_per_m, sim.drive.max_curvature_per_m, "simulate: sharpest turn (1/m).") \
  X(double, imu_accel_noise_mps2, sim.imu.accel_noise_mps2,                                       \
    "simulate: accelerometer white noise per sample.")                                            \
  X(double, imu_gyro_noise_radps, sim.imu.gyro_noise_radps,                                       \
    "simulate: gyro white noise per sample.")                                                     \
  X(double, imu_accel_bias_mps2, sim.imu.accel_bias_mps2,                                         \
    "simulate: accelerometer bias per axis (1 sigma).")                                           \
  X(double, imu_gyro_bias_radps, sim.imu.gyro_bias_radps,                                         \
    "simulate: gyro bias per axis (1 sigma).")                                                    \
  X(double, odom_speed_noise_mps, sim.odometry.speed_noise_mps,                                   \
    "simulate: odometry speed noise (1 sigma).")                                                  \
  X(double, odom_scale_error, sim.odometry.scale_error,                                           \
    "simulate: odometry speed scale error (fraction).")                                           \
  X(int32, camera_width, sim.camera.width, "simulate: image width (px).")                         \
  X(int32, camera_height, sim.camera.height, "simulate: image height (px).")                      \
  X(double, camera_fx, sim.camera.fx, "simulate: focal length x (px).")                           \
  X(double, camera_fy, sim.camera.fy, "simulate: focal length y (px).")                           \
  X(double, camera_x_m, sim.camera_mount.x_m,                                                     \
    "simulate: true camera position in the robot frame, x (m).")                                  \
  X(double, camera_y_m, sim.camera_mount.y_m, "simulate: ... y (m).")                             \
  X(double, camera_z_m, sim.camera_mount.z_m,                                                     \
    "simulate: ... z (m; the robot origin is 2 m above ground).")                                 \
  X(double, camera_pitch_deg, sim.camera_mount.pitch_down_deg,                                    \
    "simulate: true camera pitch, down positive (deg).")                                          \
  X(double, camera_roll_deg, sim.camera_mount.roll_deg, "simulate: true camera roll (deg).")      \
  X(double, camera_yaw_deg, sim.camera_mount.yaw_deg,                                             \
    "simulate: true camera yaw, left positive (deg).")                                            \
  X(double, imu_x_m, sim.imu_mount.x_m, "simulate: true IMU position in the robot frame, x (m).") \
  X(double, imu_y_m, sim.imu_mount.y_m, "simulate: ... y (m).")                                   \
  X(double, imu_z_m, sim.imu_mount.z_m, "simulate: ... z (m).")                                   \
  X(double, imu_roll_deg, sim.imu_mount.roll_deg,                                                 \
    "simulate: true IMU axes relative to the robot's: roll (deg).")                               \
  X(double, imu_pitch_deg, sim.imu_mount.pitch_deg, "simulate: ... pitch (deg).")                 \
  X(double, imu_yaw_deg, sim.imu_mount.yaw_deg, "simulate: ... yaw (deg).")                       \
  X(double, camera_jitter_s, sim.camera_timing.jitter_s,                                          \
    "simulate: capture-interval jitter (1 sigma, s).")                                            \
  X(double, drop_probability, sim.camera_timing.drop_probability,                                 \
    "simulate: chance that a camera frame is dropped.")                                           \
  X(double, depth_disparity_noise_px, sim.depth.disparity_noise_px,                               \
    "simulate: stereo disparity noise; depth sigma = z^2 sigma_d / (f B), B = 0.21 m.")           \
  X(double, depth_max_range_m, sim.depth.max_range_m,                                             \
    "simulate: depth beyond this is invalid (NaN).")                                              \
  X(double, perturb_translation_m, sim.perturb_translation_m,                                     \
    "simulate: ... and shifted this much (random directions from --seed).")                       \
  X(double, world_cell_m, sim.world.cell_m, "simulate: height-map resolution near the path (m).") \
  X(double, world_margin_m, sim.world.margin_m,                                                   \
    "simulate: the fine height map covers this distance either side of the path (m).")            \
  X(double, hill_amplitude_m, sim.world.hill_amplitude_m,                                         \
    "simulate: amplitude of the low-frequency hills (m).")                                        \
  X(int32, render_supersample, sim.render.supersample,                                            \
    "simulate: colour from N x N samples per pixel (1: the pixel centre only, which aliases "     \
    "texture finer than a pixel).")                                                               \
  X(string, image_encoding, image_encoding,                                                       \
    "simulate: camera image as sensor_msgs/Image rgb8, bgr8, rgba8, bgra8, mono8, mono16, "       \
    "bayer_rggb8, bayer_bggr8, bayer_gbrg8, bayer_grbg8, or CompressedImage jpeg / png.")         \
  X(string, depth_encoding, depth_encoding,                                                       \
    "simulate: depth as 32FC1 (m), 16UC1 (mm) or compressedDepth (16UC1 in a PNG, "               \
    "compressed_depth_image_transport).")                                                         \
  X(string, depth_output, depth_output,                                                           \
    "simulate: depth as the 'depth' topic, as a 'stereo' pair (a right camera image and its "     \
    "CameraInfo, no depth topic; label computes depth with SGBM) or 'both'.")                     \
  X(double, stereo_baseline_m, stereo_baseline_m,                                                 \
    "simulate: with --depth_output stereo|both, the right camera sits this far along the left "   \
    "camera's x axis (m, > 0).")                                                                  \
  X(double, imu_rate_hz, sim.imu.rate_hz, "simulate: IMU rate (Hz).")                             \
  X(double, odom_rate_hz, sim.odometry.rate_hz, "simulate: odometry rate (Hz).")                  \
  X(double, camera_rate_hz, sim.camera_timing.rate_hz, "simulate: camera rate (Hz).")             \
  X(int32, truth_label_rows, sim.label_rows,                                                      \
    "simulate: rows from the bottom covered by truth/terrain_p2p_class (SPEC §6).")               \
  X(double, truth_p2p_radius_m, sim.truth_radius_m,                                               \
    "simulate: radius of the true point-to-plane roughness.")                                     \
  X(string, truth_p2p_source, truth_p2p_source,                                                   \
    "simulate: true p2p roughness from each frame's noise-free 'depth' (SPEC §7 as label --p2p " \
    "would on perfect depth; ~1 s CPU a frame) or the noise-free 5 cm 'heightmap' (fast).")       \
  X(double, start_time_s, start_time_s, "simulate: IMU-clock time of the session start (s).")

SIMULATE_FLAGS(ROUGHLABEL_DEFINE_FLAG)
// Flags in other units than their fields: applied only when given, so that their printed
// defaults (the fields' defaults converted) cannot round the fields.
DEFINE_double(min_speed_kmh, kDefaults.sim.drive.min_speed_mps * 3.6,
              "simulate: slowest speed target (km/h).");
DEFINE_double(max_speed_kmh, kDefaults.sim.drive.max_speed_mps * 3.6,
              "simulate: fastest speed target (km/h).");
DEFINE_double(perturb_rotation_deg, kDefaults.sim.perturb_rotation_rad * 180.0 / M_PI,
              "simulate: rig_nominal.yaml's cam_from_robot is rotated this much from the truth.");
DEFINE_double(camera_cx, kDefaults.sim.camera.cx,
              "simulate: principal point x (px); default (width - 1) / 2.");
DEFINE_double(camera_cy, kDefaults.sim.camera.cy,
              "simulate: principal point y (px); default (height - 1) / 2.");
DEFINE_double(roughness_scale, 1.0,
              "simulate: multiplies every surface's grain and relief amplitude.");
DEFINE_string(camera_model, "pinhole",
              "simulate: the published images' lens: pinhole (rectified), plumb_bob, "
              "rational_polynomial or equidistant (fisheye); CameraInfo carries it and D.");
DEFINE_string(camera_distortion, "",
              "simulate: the lens's coefficients, comma-separated: k1,k2,p1,p2[,k3] (plumb_bob), "
              "k1,k2,p1,p2,k3,k4,k5,k6 (rational_polynomial), k1,k2,k3,k4 (equidistant).");

namespace roughlabel::apps {
namespace {

const FieldFlags& SimulateFieldFlags() {
  static const FieldFlags fields = {
      SIMULATE_FLAGS(ROUGHLABEL_FIELD_FLAG){"sim.drive.min_speed_mps", "min_speed_kmh"},
      {"sim.drive.max_speed_mps", "max_speed_kmh"},
      {"sim.perturb_rotation_rad", "perturb_rotation_deg"},
      {"sim.camera.cx", "camera_cx"},
      {"sim.camera.cy", "camera_cy"},
      {"sim.render.threads", "threads"},
      {"sim.seed", "seed"},
      {"out_dir", "out"}};
  return fields;
}

// The flags that are not plain copies of a field.
void ApplyConvertedFlags(pipeline::SimulationOptions& options) {
  if (FlagGiven("min_speed_kmh")) options.sim.drive.min_speed_mps = FLAGS_min_speed_kmh / 3.6;
  if (FlagGiven("max_speed_kmh")) options.sim.drive.max_speed_mps = FLAGS_max_speed_kmh / 3.6;
  if (FlagGiven("perturb_rotation_deg")) {
    options.sim.perturb_rotation_rad = FLAGS_perturb_rotation_deg * M_PI / 180.0;
  }
  // The principal point follows the image size unless given.
  PinholeCamera& camera = options.sim.camera;
  camera.cx = FlagGiven("camera_cx") ? FLAGS_camera_cx : (camera.width - 1) / 2.0;
  camera.cy = FlagGiven("camera_cy") ? FLAGS_camera_cy : (camera.height - 1) / 2.0;
  sim::WorldOptions& w = options.sim.world;
  for (double* a : {&w.trail_amplitude_m, &w.gravel_amplitude_m, &w.ruts_amplitude_m,
                    &w.rut_depth_m, &w.rocks_amplitude_m, &w.grass_amplitude_m, &w.trail_relief_m,
                    &w.patch_relief_m, &w.grass_relief_m}) {
    *a *= FLAGS_roughness_scale;
  }
  // Every core by default: the output does not depend on the thread count, and the p2p truth
  // from depth (~1 s CPU a frame) is most of the run.
  options.sim.render.threads = ThreadsFlag(ResolveThreads(0));
  // A sensor rate whose period is not a whole number of 1 ms steps (400 Hz) gets a finer step.
  options.sim.drive.step_s = sim::SimulationStepFor(
      options.sim.imu.rate_hz, options.sim.odometry.rate_hz, options.sim.drive.step_s);
  io::ApplyTopicOverrides(TopicOverrideFlags(), &options.topics);
}

}  // namespace

StatusOr<pipeline::SimulationOptions> SimulationOptionsFromFlags() {
  // Up to 50 x keeps the tallest grain (rocks, 16 cm) within the world's 10 m bound.
  if (!InRange(FLAGS_roughness_scale, 0.0, 50.0)) {
    return Status::Error("--roughness_scale must be in [0, 50] (got " +
                         std::to_string(FLAGS_roughness_scale) + ")");
  }
  pipeline::SimulationOptions options;
  options.out_dir = FLAGS_out;
  if (FlagGiven("seed")) options.sim.seed = static_cast<uint64_t>(FLAGS_seed);
  SIMULATE_FLAGS(ROUGHLABEL_SET_FIELD)
  options.overwrite = FLAGS_overwrite;
  ApplyConvertedFlags(options);
  auto model = geometry::ParseDistortionModel(FLAGS_camera_model);
  if (!model.ok()) return Status::Error("--camera_model: " + model.status().message());
  options.lens.model = *model;
  options.lens.coeffs.clear();
  if (!FLAGS_camera_distortion.empty()) {
    std::stringstream list(FLAGS_camera_distortion);
    std::string item;
    while (std::getline(list, item, ',')) {
      char* end = nullptr;
      const double v = std::strtod(item.c_str(), &end);
      if (item.empty() || end != item.c_str() + item.size()) {
        return Status::Error("--camera_distortion: '" + item +
                             "' is not a number (comma-separated coefficients, e.g. "
                             "-0.28,0.07,0.001,-0.001)");
      }
      options.lens.coeffs.push_back(v);
    }
  }
  if (options.lens.model == geometry::DistortionModel::kNone && !options.lens.coeffs.empty()) {
    return Status::Error(
        "--camera_distortion needs a --camera_model (plumb_bob, "
        "rational_polynomial or equidistant); pinhole has no coefficients");
  }
  if (options.lens.model != geometry::DistortionModel::kNone && options.lens.coeffs.empty()) {
    return Status::Error("--camera_model " + FLAGS_camera_model +
                         " needs --camera_distortion (its coefficients)");
  }
  return options;
}

std::map<std::string, std::string> SimulationIdentityFlags() {
  std::vector<gflags::CommandLineFlagInfo> all;
  gflags::GetAllFlags(&all);
  // The flags given (a flag left at its default is the version's default: the version says it,
  // and a new flag does not make every earlier simulation stale).
  std::map<std::string, std::string> flags = {{"roughlabel_version", kVersion}};
  for (const auto& f : all) {
    if (!f.is_default && f.filename.size() >= 19 &&
        f.filename.compare(f.filename.size() - 19, 19, "simulate_command.cc") == 0) {
      flags[f.name] = f.current_value;
    }
  }
  return flags;
}

int RunSimulate(const Args& args) {
  if (!args.empty())
    return Fail("simulate", "unexpected argument '" + args[0] + "'; use --out DIR");
  if (FLAGS_out.empty()) return Fail("simulate", "--out DIR is required");
  const auto options = SimulationOptionsFromFlags();
  if (!options.ok()) return Fail("simulate", options.status().message());
  const auto summary = pipeline::SimulateSession(*options);
  if (!summary.ok()) {
    return Fail("simulate", WithFlagNames(summary.status().message(), SimulateFieldFlags()));
  }
  std::cout << pipeline::FormatSimulationSummary(*summary);
  return 0;
}

}  // namespace roughlabel::apps
