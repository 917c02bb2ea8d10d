// `roughlabel label`: IMU roughness labels for every camera frame of a bag (SPEC §3-6, §10;
// thesis chapters 3.1 and 4). Joins io (bag, rig, files) to the pure modules imu,
// trajectory, labeling (and pointcloud for --p2p).
//
// Output tree (SPEC §10, io/label_layout.h), written atomically, frame files skipped when
// already present:
//   images/NNNNNN.png  labels_imu/NNNNNN.png  labels_imu_value/NNNNNN.tiff
//   velocity_mask/NNNNNN.tiff  overlays/NNNNNN.jpg  [labels_p2p/, p2p_distance/ with --p2p]
//   frames.csv  path.csv  metric.csv  plots/imu_signal.png  plots/path.png  manifest.json
// With frames_dir, images/ is a relative symlink to the extracted frames folder's images.
// With no_images only metric.csv, path.csv, the plots and the manifest are written (for a
// bag without a camera, e.g. the real Jackal bag).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "roughlabel/core/rig.h"
#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"
#include "roughlabel/geometry/stereo_depth.h"
#include "roughlabel/imu/mounting_check.h"
#include "roughlabel/imu/roughness_metric.h"
#include "roughlabel/imu/speed_normalization.h"
#include "roughlabel/labeling/occlusion.h"
#include "roughlabel/labeling/path_projection.h"
#include "roughlabel/labeling/perspective_labeler.h"
#include "roughlabel/trajectory/dead_reckoning.h"
#include "roughlabel/trajectory/stream_check.h"

namespace roughlabel::pipeline {

enum class YawRateSource { kGyro, kOdom };
enum class P2PNeighbors { kLabeled, kAllValid };
// Point-to-plane on one frame's depth (kNone, today's per-frame labels), or on the depth of a
// window of frames fused into it (kWindow, issue 20; pointcloud/depth_fusion.h). kAuto: kWindow
// when a calibration or a trajectory is given (the poses are then worth fusing by), else kNone.
enum class P2PFusion { kAuto, kNone, kWindow };

struct LabelOptions {
  // Inputs.
  std::string bag_path;
  // Rig YAML (SPEC §2). May be empty only with no_images (then the default Rig is used:
  // identity imu_from_robot, g = 9.81, topics from the topic_* fields).
  std::string rig_path;
  // Calibration YAML (same keys as a rig): its cam_from_robot, imu_from_robot and
  // time_offset_s replace the rig's. Empty = none.
  std::string calibration_path;
  // CSV t,x,y,theta replacing dead reckoning (SPEC §4), resampled at the IMU stamps.
  std::string trajectory_path;
  std::string out_dir;
  // Extracted frames folder (pipeline/extract_frames.h), "" = none. When set, the frames are
  // first extracted there unless it holds a complete extraction of this bag and image topic
  // (so the first run of a session extracts and every later one reuses it); the frames' indices
  // and stamps then come from its frames_index.csv (no image is decoded for IMU labels; with
  // p2p the bag's images and depth are still read), out_dir/images is not written but made a
  // relative symlink to frames_dir/images, and overlays read their RGB from the folder. Every
  // other output is byte-identical to a run without it. A folder of another bag is refused.
  std::string frames_dir;
  // Topic overrides ("" = the rig file's), applied by io::ApplyTopicOverrides.
  RigTopics topics_override{"", "", "", "", "", "", ""};

  // IMU metric (SPEC §3). metric.sample_rate_hz is replaced by the IMU's (median stamp
  // interval) before bandpower uses it.
  imu::ImuMetricOptions metric;
  // Divide the metric by a power of the speed (issue 17, imu/speed_normalization.h): the speed
  // is the odometry's at the IMU stamps; a fitted exponent is fitted over the whole session.
  imu::SpeedNormalizationOptions speed_normalization;
  imu::ImuClasses classes = imu::ImuClasses::kCoarse;
  // Dead reckoning (SPEC §4).
  YawRateSource yaw_rate_source = YawRateSource::kGyro;
  // Sync (SPEC §5). sync.time_offset_s is replaced by the rig's / calibration's unless
  // time_offset_override_s is set.
  trajectory::SyncOptions sync;
  std::optional<double> time_offset_override_s;
  // Projection (SPEC §5); projection.path_height_m is replaced by the rig's.
  labeling::ProjectionOptions projection;
  // Labeler (SPEC §6); width, height and classes are set from the camera and `classes`.
  // labeler.footprint = kMetric paints each path point as wide as the ground between its
  // wheel tracks (issue 20), the tracks vehicle_width_m apart: 0 = the rig's
  // `vehicle_width_m`, or kDefaultVehicleWidthM when the rig has none.
  labeling::LabelerOptions labeler;
  double vehicle_width_m = 0.0;
  // A frame whose mean speed over the labeled path is below this gets no label ("robot
  // stopped"): its footprint would be the robot's own position smeared over the image.
  double min_speed_mps = 0.3;

  // Sensor streams (trajectory/stream_check.h): non-finite samples dropped and counted, a
  // stream with too many of them, a stamp jump or stamps that do not advance refused; the
  // IMU's mean specific force must lie near robot +z under the rig (imu/mounting_check.h).
  trajectory::StreamCheckOptions streams;
  imu::ImuMountingOptions imu_mounting;
  // A run that labels fewer than this fraction of the frames it saw fails with the reasons'
  // counts (a wrong clock, offset or sync setting labels nothing and must not look fine).
  double min_labeled_fraction = 0.01;

  // Output.
  bool no_images = false;              // IMU-only: metric, path and plots; frames are not read
  bool write_overlays = true;          // overlays/NNNNNN.<overlay_format>
  std::string overlay_format = "jpg";  // jpg (small) | png (lossless)
  bool write_plots = true;             // plots/imu_signal.png, plots/path.png
  // labels_time/NNNNNN.tiff: when each labeled pixel's path point was driven, seconds after
  // the frame's corrected stamp; `evaluate` scores against it where the robot was then.
  bool write_label_time = false;
  int max_frames = 0;    // stop after this many frames (0 = all)
  bool progress = true;  // frames done, frames/s, ETA on stderr every ~2 s
  // An out_dir holding another run's outputs (other bag, rig, calibration, trajectory or
  // settings) is refused unless this is set; then the tool's own files there are removed
  // first (never any other file). The same run's outputs are resumed either way.
  bool overwrite = false;

  // Occlusion check (issue 20, labeling/occlusion.h): where the bag has depth (the rig's depth
  // topic, sensor_msgs/Image), a labeled pixel whose depth is shorter than the camera z of the
  // path point that painted its row by more than the tolerance gets no label (no-information /
  // NaN). Without a depth topic it does nothing (the manifest says so); false reproduces the
  // thesis's labels byte for byte. A frame left with no labeled pixel gets `path_occluded`.
  bool occlusion_check = true;
  labeling::OcclusionOptions occlusion;

  // Point-to-plane labels on the IMU mask (SPEC §7).
  bool p2p = false;
  double p2p_radius_m = 0.2;
  std::string p2p_mode = "abs";  // abs | max | mean
  bool p2p_include_query = false;
  P2PNeighbors p2p_neighbors = P2PNeighbors::kLabeled;
  // Depth fusion for p2p (issue 20 part 1, docs/labeler.md): frame k's p2p runs on the
  // inverse-variance weighted mean of its depth and that of the frames k - before .. k + after,
  // moved into frame k's camera by the path poses at their corrected stamps and cam_from_robot.
  P2PFusion p2p_fusion = P2PFusion::kAuto;
  int p2p_fusion_frames_after = 12;
  int p2p_fusion_frames_before = 0;
  // Of the window, every n-th frame from k (k + n, k + 2n, ...; also before): fewer views,
  // the same reach along the path.
  int p2p_fusion_frame_step = 2;
  // The neighbour cloud is the fused depth on every n-th row and column (1 = every pixel);
  // the queries are every labeled pixel either way.
  int p2p_fusion_neighbor_stride = 2;
  // Correct each neighbour frame's pose against the frame's own depth (pitch, roll, height
  // about the ground normal) before fusing.
  bool p2p_fusion_align = true;
  // Stereo depth (issue 18): the matcher used when the rig names a right image and no depth
  // topic (geometry/stereo_depth.h; the defaults are docs/decisions.md's).
  geometry::StereoMatcherOptions stereo;
  double p2p_fusion_max_range_m = 20.0;  // neighbour depth farther than this is not used (m)
  // The stereo noise model: sigma(z) = z^2 disparity_noise / (fx baseline), fx the camera's
  // (the simulator's 0.15 px and 0.21 m, a MultiSense S21).
  double p2p_disparity_noise_px = 0.15;
  double p2p_stereo_baseline_m = 0.21;
  double p2p_fusion_gate_sigmas = 3.0;  // samples off the reference by more are dropped
  int threads = 1;

  // For the manifest: the command line and every flag (name -> value).
  std::string command_line;
  std::map<std::string, std::string> flags;

  // Every numeric field and the nested options (`metric.`, `speed_normalization.`, `sync.`,
  // `projection.`, `labeler.`, `occlusion.`), finite and in range; overlay_format; the p2p_*
  // fields when p2p is set.
  Status Check() const;
};

// The simulated vehicle's track (sim/vehicle), and evaluate's default footprint width.
inline constexpr double kDefaultVehicleWidthM = 1.4;
// The width the metric footprint uses (see LabelOptions::vehicle_width_m).
double VehicleWidthM(const LabelOptions& options, const Rig& rig);

// Where a LabelSession's wall time went (issue 19), measured with steady_clock. Never written
// to a file (every output stays byte-identical between runs); `label --timing` prints it
// (FormatLabelStages). Serial stages are wall seconds of the calling thread; the frame loop's
// pool jobs are summed over the threads that ran them (worker seconds), so a loop whose
// `frames_s` is near its reading thread's `frame_read_s + frame_label_s` is bound by that
// thread, and one near job_*_s / pool_threads by the jobs.
struct LabelStageTimes {
  // The calling thread, in order (wall seconds).
  double open_s = 0.0;          // option checks, bag index, rig, the out folder's plan
  double read_signals_s = 0.0;  // IMU and odometry messages, stream and mounting checks
  double compute_path_s = 0.0;  // IMU metric, speed normalisation, dead reckoning / trajectory
  double setup_frames_s = 0.0;  // CameraInfo, frames folder, first-frame probe, out folder
  double frames_s = 0.0;        // the frame loop, until the pool's last job is done
  double finish_s = 0.0;        // frames.csv, the frame checks, manifest.json
  // Parts of frames_s on the reading thread.
  double frame_read_s = 0.0;   // bag parsing and image decoding (BagReader::ForEachFrame)
  double frame_label_s = 0.0;  // sync, path projection, row-wise labels (per frame)
  double frame_wait_s = 0.0;   // in the pool: a free queue slot, the last jobs; with one
                               // thread the jobs themselves (they run inline)
  // Pool jobs, summed over the threads that ran them (worker seconds). The first two run
  // beside the frames (first, inline, with one thread); without camera on the calling thread.
  double signal_outputs_s = 0.0;  // path.csv, metric.csv, plots
  double checksum_s = 0.0;        // the bag checksum (FNV-1a over the bag; 0 with a frames folder)
  double job_images_s = 0.0;      // encode + write images/, labels_imu/, value and velocity TIFFs
  double job_overlay_s = 0.0;     // render + encode overlays/
  double job_p2p_s = 0.0;         // point-to-plane labels + their files
  int pool_threads = 1;           // workers of the frame pool (1 = inline)
};

struct LabelSummary {
  std::string out_dir;
  int imu_samples = 0;
  int odom_samples = 0;
  double duration_s = 0.0;     // IMU time span
  double path_length_m = 0.0;  // of the path used
  int frames = 0;              // frames seen
  int frames_labeled = 0;
  int frames_already_done = 0;  // skipped because their files existed (rerun)
  // With frames_dir: PNGs this run wrote into the frames folder (0 = reused a complete one).
  int frames_extracted = 0;
  std::map<std::string, int> reasons;  // why frames got no label, with counts
  StampStats imu_stamps, odom_stamps, image_stamps;
  trajectory::StreamHealth imu_health, odom_health;            // non-finite samples dropped, gaps
  imu::GravityDirection imu_gravity;                           // mean specific force, robot frame
  double first_frame_stamp_s = 0.0, last_frame_stamp_s = 0.0;  // camera clock
  uint64_t bag_bytes = 0;
  double seconds = 0.0;           // wall time of LabelSession
  LabelStageTimes stages;         // where `seconds` went (never in an output file)
  bool used_camera_info = false;  // P from CameraInfo (else from the rig's camera:)
  // The lens the frames were rectified from at read ("plumb_bob [k1, ...]"; "" = none: the
  // images are rectified already). Issue 18.
  std::string rectified_from;
  // With --p2p and a rig naming a right image and no depth topic: where the depth came from
  // (StereoSource::Describe, "stereo /camera/right/... (B 0.21 m, ...)"); "" = a depth topic.
  std::string stereo_depth_from;
  double imu_sample_rate_hz = 0.0;  // 1 / median IMU stamp interval
  // With speed_normalization: the exponent used (given or fitted) and the fit, if fitted.
  double speed_exponent = 0.0;
  std::optional<imu::SpeedExponentFit> speed_fit;
  // Occlusion check: whether it ran (and why not), labeled frames checked against depth,
  // labeled frames without a depth frame of their size, pixels it cleared.
  bool occlusion_active = false;
  std::string occlusion_note;
  int occlusion_frames_checked = 0;
  int occlusion_frames_without_depth = 0;
  int64_t occluded_pixels = 0;
};

// Parsers for the command-line spellings.
StatusOr<YawRateSource> ParseYawRateSource(const std::string& name);  // gyro | odom
StatusOr<P2PNeighbors> ParseP2PNeighbors(const std::string& name);
StatusOr<P2PFusion> ParseP2PFusion(const std::string& name);  // auto | none | window
std::string P2PFusionName(P2PFusion fusion);
// Whether this run's p2p fuses depth: p2p set and p2p_fusion kWindow, or kAuto with a
// calibration or a trajectory.
bool P2PFusionActive(const LabelOptions& options);  // labeled | all_valid
std::string YawRateSourceName(YawRateSource source);
std::string P2PNeighborsName(P2PNeighbors neighbors);

// Runs the whole labeler. Frames that cannot be labeled get a reason in frames.csv and the
// run goes on; bad inputs (missing files, topics, rig keys) are errors naming what and where.
StatusOr<LabelSummary> LabelSession(const LabelOptions& options);

// One line for people, e.g. "labeled 87 of 90 frames (3 path_not_in_view) in 4.2 s".
std::string FormatLabelSummary(const LabelSummary& summary);

// The stage times, one "timing: STAGE SECONDS s MS ms/frame" line each (ms per frame seen),
// for `label --timing` and scripts/bench_label_stages.sh.
std::string FormatLabelStages(const LabelSummary& summary);

}  // namespace roughlabel::pipeline
