// `roughlabel simulate` (SPEC §11): a synthetic session written as a real ROS1 bag, with the
// truth beside it. Frames are rendered and written one at a time (bounded memory).
//
//   DIR/session.bag                         IMU 200 Hz, odometry 50 Hz, RGB + depth +
//                                           CameraInfo 10 Hz (topics of configs/rig_sim.yaml)
//   DIR/rig_nominal.yaml                    what a user would have: perturbed extrinsics, offset 0
//   DIR/truth/rig.yaml                      the true rig (with the true time offset)
//   DIR/truth/trajectory.csv                t,x,y,theta of the robot frame at the IMU stamps
//   DIR/truth/frames.csv                    per image: index, stamp_s, capture_imu_s, sequence,
//                                           robot pose at the exposure (x, y, z, yaw, pitch,
//                                           roll; nearest 1 ms step), world_from_cam (x, y, z,
//                                           qw, qx, qy, qz; interpolated)
//   DIR/truth/terrain_p2p_class/<index>.png true point-to-plane class per pixel (4 = none)
//   DIR/truth/terrain.csv                   t,surface,front_axle,rear_axle at the IMU stamps:
//                                           the surface under the robot origin and the axles
//   DIR/truth/footprint/<index>.tiff        float32, label rows: ground-plane distance (m) of
//                                           the seen ground point to the driven centreline
//                                           (sim/footprint.h; +inf beyond 5 m, NaN for sky)
//   DIR/truth/range/<index>.tiff            float32, label rows: the seen point's camera z (m)
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "roughlabel/core/rig.h"
#include "roughlabel/core/status.h"
#include "roughlabel/geometry/lens_distortion.h"
#include "roughlabel/io/output_dir.h"
#include "roughlabel/sim/simulator.h"

namespace roughlabel::pipeline {

// Footprint truth folders (issue 20), relative to the session's directory.
inline constexpr char kTruthFootprintDir[] = "truth/footprint";
inline constexpr char kTruthRangeDir[] = "truth/range";

struct SimulationOptions {
  std::string out_dir;
  sim::SimulatorOptions sim;
  RigTopics topics;                    // defaults = configs/rig_sim.yaml
  double start_time_s = 1500000000.0;  // IMU-clock time of the session start (2017-07-14)
  // The camera image as sensor_msgs/Image rgb8, bgr8, rgba8, bgra8, mono8, mono16,
  // bayer_rggb8 / bggr8 / gbrg8 / grbg8, or as CompressedImage jpeg or png.
  std::string image_encoding = "rgb8";
  // Depth as sensor_msgs/Image 32FC1 (m) or 16UC1 (mm, as a RealSense), or as
  // compressed_depth_image_transport's compressedDepth (16UC1 in a PNG).
  std::string depth_encoding = "32FC1";
  // The lens of the published images (issue 18): with a model and non-zero coefficients the
  // colour and depth images are those of that lens (raw, as a driver publishes image_raw),
  // CameraInfo carries the model and D, and K = P = the pinhole camera `sim.camera`. Every
  // truth image stays in the pinhole (rectified) camera: what `label` works in.
  geometry::LensDistortion lens;
  // What the session publishes for depth (issue 18): "depth" (the depth topic, as before),
  // "stereo" (a right camera image instead: the left camera displaced by +stereo_baseline_m
  // along its x axis, same orientation and K, through the same lens, on
  // `stereo_topics.right_image` with its CameraInfo, P[3] = -fx * B; the rigs name it and no
  // depth topic) or "both".
  std::string depth_output = "depth";
  double stereo_baseline_m = 0.21;  // MultiSense S21, as the depth noise model (sensors.h)
  std::string right_image_topic = "/camera/right/image_rect_color";
  std::string right_camera_info_topic = "/camera/right/camera_info";
  double camera_latency_s = 0.04;  // bag receive time = capture + latency
  // DIR holding an earlier session's files is refused unless set; then those files (and only
  // those: SimulationLayout) are replaced. Other files in DIR are always kept.
  bool overwrite = false;
  // Where the true point-to-plane roughness comes from: "depth" (SPEC §7 on each frame's
  // noise-free depth image, label rows as queries and neighbours: what `label --p2p` would
  // compute from perfect depth, so a labeler can match it; ~1 s CPU a full frame) or
  // "heightmap" (the noise-free surface sampled on the world's 5 cm lattice, cached; fast, but
  // no depth-based labeler can match its sampling: issue 20 part 0, docs/decisions.md).
  std::string truth_p2p_source = "depth";

  // Every field in range, the simulator's included ("`sim.drive.duration_s` must be ...").
  Status Check() const;
};

struct SimulationSummary {
  std::string out_dir;
  std::string bag_path;
  uint64_t seed = 0;
  double duration_s = 0.0;
  int images = 0;  // written image messages (= truth PNGs)
  int dropped_frames = 0;
  int imu_samples = 0;
  int odometry_samples = 0;
  double path_length_m = 0.0;
  double mean_speed_mps = 0.0;
  double max_speed_mps = 0.0;
  double time_offset_s = 0.0;
  uint64_t world_cells = 0;
  uint64_t bag_bytes = 0;
  std::array<int64_t, 5> truth_class_pixels{};  // classes 0..3 and no-information
  // Wall-clock seconds (for people and the benchmark; never written into the outputs).
  double build_s = 0.0, render_s = 0.0, write_s = 0.0, total_s = 0.0;
};

// The files `simulate` writes in DIR (the list above).
io::OutputLayout SimulationLayout();

// Writes into a hidden folder in DIR and moves the files into place at the end, so that a
// failure (a full disk included) leaves DIR as it was.
StatusOr<SimulationSummary> SimulateSession(const SimulationOptions& options);
std::string FormatSimulationSummary(const SimulationSummary& summary);

}  // namespace roughlabel::pipeline
