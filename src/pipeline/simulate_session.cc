#include "roughlabel/pipeline/simulate_session.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "roughlabel/core/options_check.h"
#include "roughlabel/io/bag_writer.h"
#include "roughlabel/io/files.h"
#include "roughlabel/io/label_layout.h"
#include "roughlabel/io/output_dir.h"
#include "roughlabel/io/rig_io.h"
#include "roughlabel/pointcloud/roughness.h"
#include "roughlabel/sim/footprint.h"

namespace roughlabel::pipeline {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::string Comment(const SimulationOptions& o, const char* what) {
  std::ostringstream out;
  out << "# " << what << " of a session made by `roughlabel simulate` (seed " << o.sim.seed
      << ", duration " << o.sim.drive.duration_s << " s)\n";
  return out.str();
}

// SPEC §7 on the noise-free depth: every valid pixel of the label rows is a query and a
// neighbour (the thesis's neighbour cloud is the labeled pixels).
StatusOr<cv::Mat> DepthTruthClass(const cv::Mat& true_depth, const sim::SimulatorOptions& o) {
  cv::Mat mask(true_depth.size(), CV_8UC1, cv::Scalar(0));
  const int first_row = std::max(0, true_depth.rows - o.label_rows);
  mask.rowRange(first_row, true_depth.rows).setTo(255);
  pointcloud::RoughnessOptions options;
  options.radius_m = o.truth_radius_m;
  options.num_threads = std::max(1, o.render.threads);
  ROUGHLABEL_ASSIGN_OR_RETURN(
      const cv::Mat distance,
      pointcloud::ComputeOrganizedRoughness(true_depth, o.camera, mask, mask, options));
  cv::Mat classes(true_depth.size(), CV_8UC1, cv::Scalar(sim::kNoInformationClass));
  for (int v = first_row; v < true_depth.rows; ++v) {
    const float* d = distance.ptr<float>(v);
    uint8_t* c = classes.ptr<uint8_t>(v);
    for (int u = 0; u < true_depth.cols; ++u) {
      if (std::isfinite(d[u])) c[u] = static_cast<uint8_t>(sim::RoughnessClass(d[u]));
    }
  }
  return classes;
}

// The RGB render as a camera driver would publish it in `encoding` (raw encodings only).
cv::Mat EncodeCameraImage(const cv::Mat& rgb, const std::string& encoding) {
  cv::Mat out;
  if (encoding == "rgb8") return rgb;
  if (encoding == "bgr8") {
    cv::cvtColor(rgb, out, cv::COLOR_RGB2BGR);
  } else if (encoding == "rgba8") {
    cv::cvtColor(rgb, out, cv::COLOR_RGB2RGBA);
  } else if (encoding == "bgra8") {
    cv::cvtColor(rgb, out, cv::COLOR_RGB2BGRA);
  } else if (encoding == "mono8" || encoding == "mono16") {
    cv::cvtColor(rgb, out, cv::COLOR_RGB2GRAY);
    if (encoding == "mono16") out.convertTo(out, CV_16UC1, 256.0);
  } else {
    // Bayer: each pixel keeps the one colour of its filter; the pattern names the top-left
    // 2 x 2 block (rggb: R G / G B).
    const std::string p = encoding.substr(6, 4);
    out.create(rgb.rows, rgb.cols, CV_8UC1);
    auto channel = [](char c) { return c == 'r' ? 0 : c == 'g' ? 1 : 2; };
    for (int r = 0; r < rgb.rows; ++r) {
      const cv::Vec3b* in = rgb.ptr<cv::Vec3b>(r);
      uint8_t* row = out.ptr<uint8_t>(r);
      for (int c = 0; c < rgb.cols; ++c) row[c] = in[c][channel(p[2 * (r % 2) + c % 2])];
    }
  }
  return out;
}

Status WriteDepth(io::BagWriter* bag, const std::string& topic, double stamp,
                  const cv::Mat& depth_m, const SimulationOptions& o, double receive) {
  if (o.depth_encoding == "32FC1") {
    return bag->WriteImage(topic, stamp, depth_m, "32FC1", "camera", receive);
  }
  if (o.depth_encoding == "compressedDepth") {
    // As a RealSense with compressed_depth_image_transport: millimetres in a PNG.
    return bag->WriteCompressedDepth(topic, stamp, depth_m, "16UC1", o.sim.depth.max_range_m,
                                     "camera", receive);
  }
  cv::Mat mm(depth_m.rows, depth_m.cols, CV_16UC1);
  for (int r = 0; r < depth_m.rows; ++r) {
    const float* z = depth_m.ptr<float>(r);
    uint16_t* out = mm.ptr<uint16_t>(r);
    for (int c = 0; c < depth_m.cols; ++c) {
      const long v = std::isfinite(z[c]) && z[c] > 0.0f ? std::lround(z[c] * 1000.0) : 0;
      out[c] = v >= 1 && v <= 65535 ? static_cast<uint16_t>(v) : 0;
    }
  }
  return bag->WriteImage(topic, stamp, mm, "16UC1", "camera", receive);
}

}  // namespace

Status SimulationOptions::Check() const {
  if (out_dir.empty()) return Status::Error("`out_dir` is required: the session's directory");
  const std::set<std::string> images = {"rgb8",        "bgr8",        "rgba8",       "bgra8",
                                        "mono8",       "mono16",      "bayer_rggb8", "bayer_bggr8",
                                        "bayer_gbrg8", "bayer_grbg8", "jpeg",        "png"};
  ROUGHLABEL_CHECK_FIELD(images.count(image_encoding) > 0, "image_encoding",
                         "rgb8, bgr8, rgba8, bgra8, mono8, mono16, bayer_rggb8, bayer_bggr8, "
                         "bayer_gbrg8, bayer_grbg8, jpeg or png",
                         "'" + image_encoding + "'");
  ROUGHLABEL_CHECK_FIELD(
      depth_encoding == "32FC1" || depth_encoding == "16UC1" || depth_encoding == "compressedDepth",
      "depth_encoding", "32FC1, 16UC1 or compressedDepth", "'" + depth_encoding + "'");
  ROUGHLABEL_CHECK_FIELD(truth_p2p_source == "heightmap" || truth_p2p_source == "depth",
                         "truth_p2p_source", "heightmap or depth", "'" + truth_p2p_source + "'");
  // A ROS time is > 0 and below 2^32 s; the camera stamps precede the IMU clock by up to the
  // 10 s time offset, and the drive lasts up to an hour.
  ROUGHLABEL_CHECK_FIELD(InRange(start_time_s, 100.0, 4e9), "start_time_s",
                         "in [100, 4e9] s (a ROS time)", start_time_s);
  ROUGHLABEL_CHECK_FIELD(NonNegative(camera_latency_s) && camera_latency_s < 10.0,
                         "camera_latency_s", "in [0, 10) s", camera_latency_s);
  ROUGHLABEL_CHECK_FIELD(
      depth_output == "depth" || depth_output == "stereo" || depth_output == "both", "depth_output",
      "depth, stereo or both", "'" + depth_output + "'");
  ROUGHLABEL_CHECK_FIELD(
      std::isfinite(stereo_baseline_m) && stereo_baseline_m > 0.0 && stereo_baseline_m <= 10.0,
      "stereo_baseline_m", "in (0, 10] m", stereo_baseline_m);
  if (depth_output != "depth" && (right_image_topic.empty() || right_camera_info_topic.empty())) {
    return Status::Error(
        "`right_image_topic` and `right_camera_info_topic` must be named with "
        "`depth_output` " +
        depth_output);
  }
  if (const Status lens_ok = lens.Check(); !lens_ok.ok()) {
    return Status::Error("`lens`: " + lens_ok.message());
  }
  return InField("sim", sim.Check());
}

namespace {

constexpr char kSessionBag[] = "session.bag";

// The raw (distorted) image of `lens` from the pinhole render: raw pixel (u, v) shows the
// pinhole pixel K Undistort(K^-1 (u, v)) (geometry/lens_distortion.h). Maps for cv::remap;
// a raw pixel whose ray the model cannot invert (outside a real lens's view) maps outside.
struct DistortionMaps {
  cv::Mat x, y;  // CV_32FC1, pinhole pixel of each raw pixel
  bool empty() const { return x.empty(); }
};

DistortionMaps MakeDistortionMaps(const PinholeCamera& K, const geometry::LensDistortion& lens) {
  DistortionMaps maps;
  if (lens.IsIdentity()) return maps;
  maps.x.create(K.height, K.width, CV_32FC1);
  maps.y.create(K.height, K.width, CV_32FC1);
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      bool converged = false;
      const Eigen::Vector2d x =
          geometry::Undistort(lens, {(u - K.cx) / K.fx, (v - K.cy) / K.fy}, &converged);
      maps.x.at<float>(v, u) = converged ? static_cast<float>(K.fx * x.x() + K.cx) : -1e6f;
      maps.y.at<float>(v, u) = converged ? static_cast<float>(K.fy * x.y() + K.cy) : -1e6f;
    }
  }
  return maps;
}

// The published images through the lens: colour bilinear, depth nearest (NaN outside).
void ApplyLens(const DistortionMaps& maps, sim::SimulatedFrame* frame) {
  if (maps.empty()) return;
  cv::Mat rgb, depth;
  cv::remap(frame->rgb, rgb, maps.x, maps.y, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar::all(0));
  cv::remap(frame->depth, depth, maps.x, maps.y, cv::INTER_NEAREST, cv::BORDER_CONSTANT,
            cv::Scalar::all(std::numeric_limits<double>::quiet_NaN()));
  frame->rgb = rgb;
  frame->depth = depth;
}

// The right camera's raw image through the lens (colour bilinear, as ApplyLens).
cv::Mat ApplyLensToImage(const DistortionMaps& maps, const cv::Mat& rgb) {
  if (maps.empty()) return rgb;
  cv::Mat out;
  cv::remap(rgb, out, maps.x, maps.y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  return out;
}

Status WriteCameraImage(io::BagWriter* bag, const std::string& topic, double stamp,
                        const cv::Mat& rgb, const std::string& encoding, double receive) {
  if (encoding == "jpeg" || encoding == "png") {
    return bag->WriteCompressedImage(topic, stamp, rgb, encoding, "camera", receive);
  }
  return bag->WriteImage(topic, stamp, EncodeCameraImage(rgb, encoding), encoding, "camera",
                         receive);
}

// Simulates into `dir` (the staging folder); fills `summary` but its paths.
Status WriteSession(const SimulationOptions& o, const std::string& dir,
                    std::chrono::steady_clock::time_point t_start, SimulationSummary& summary) {
  const std::string bag_path = dir + "/" + kSessionBag;
  summary.seed = o.sim.seed;
  summary.duration_s = o.sim.drive.duration_s;
  summary.time_offset_s = o.sim.camera_timing.time_offset_s;

  ROUGHLABEL_ASSIGN_OR_RETURN(sim::Scenario scenario, sim::BuildScenario(o.sim));
  const bool stereo = o.depth_output != "depth";
  RigTopics rig_topics = o.topics;
  if (stereo) {
    rig_topics.right_image = o.right_image_topic;
    rig_topics.right_camera_info = o.right_camera_info_topic;
  }
  if (o.depth_output == "stereo") rig_topics.depth.clear();
  scenario.true_rig.topics = rig_topics;
  scenario.nominal_rig.topics = rig_topics;
  summary.world_cells = scenario.world.num_cells();
  summary.build_s = Seconds(t_start);

  const std::string truth_dir = dir + "/truth";
  const std::string class_dir = truth_dir + "/terrain_p2p_class";
  const std::string footprint_dir = dir + "/" + kTruthFootprintDir;
  const std::string range_dir = dir + "/" + kTruthRangeDir;
  for (const std::string& d : {class_dir, footprint_dir, range_dir}) {
    ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(d));
  }

  // Trajectory truth, on the IMU clock.
  Path truth = scenario.truth_path;
  for (PathSample& s : truth) s.t_s += o.start_time_s;
  for (size_t i = 1; i < scenario.truth_path.size(); ++i) {
    summary.path_length_m +=
        std::hypot(truth[i].x_m - truth[i - 1].x_m, truth[i].y_m - truth[i - 1].y_m);
  }
  const size_t recorded_steps = std::min(
      scenario.vehicle.size(),
      static_cast<size_t>(std::lround(o.sim.drive.duration_s / scenario.vehicle.step_s)) + 1);
  for (size_t k = 0; k < recorded_steps; ++k) {
    summary.mean_speed_mps += scenario.vehicle.speed_mps[k] / recorded_steps;
    summary.max_speed_mps = std::max(summary.max_speed_mps, scenario.vehicle.speed_mps[k]);
  }

  ROUGHLABEL_ASSIGN_OR_RETURN(auto bag, io::BagWriter::Create(bag_path));
  const RigTopics& topics = o.topics;
  const PinholeCamera& K = o.sim.camera;
  Eigen::Matrix3d K_matrix;
  K_matrix << K.fx, 0.0, K.cx, 0.0, K.fy, K.cy, 0.0, 0.0, 1.0;
  const Eigen::Matrix<double, 3, 4> P = K.Projection();
  // The right camera of the rectified pair (ROS): P[3] = -fx * B.
  Eigen::Matrix<double, 3, 4> P_right = P;
  P_right(0, 3) = -K.fx * o.stereo_baseline_m;
  Eigen::Isometry3d left_from_right = Eigen::Isometry3d::Identity();
  left_from_right.translation() = Eigen::Vector3d(o.stereo_baseline_m, 0.0, 0.0);

  const DistortionMaps lens_maps = MakeDistortionMaps(K, o.lens);
  sim::RenderOptions render_options = o.sim.render;
  sim::Renderer renderer(scenario.world, K, render_options);
  sim::TerrainRoughness roughness(scenario.world, o.sim.truth_radius_m);
  // Footprint truth (issue 20): the driven centreline is the recorded true path.
  std::vector<Eigen::Vector2d> centre_points;
  centre_points.reserve(scenario.truth_path.size());
  for (const PathSample& p : scenario.truth_path) centre_points.emplace_back(p.x_m, p.y_m);
  // One copy per render thread (each caches its own cells; the values are the same).
  std::vector<sim::CentrelineDistance> centreline(std::max(1, render_options.threads),
                                                  sim::CentrelineDistance(centre_points));

  size_t next_imu = 0, next_odom = 0;
  auto write_sensors_until = [&](double receive_s) -> Status {
    while (next_imu < scenario.imu.size() &&
           o.start_time_s + scenario.imu[next_imu].t_s <= receive_s) {
      ImuSample s = scenario.imu[next_imu++];
      s.t_s += o.start_time_s;
      ROUGHLABEL_RETURN_IF_ERROR(bag->WriteImu(topics.imu, s, "imu"));
    }
    while (next_odom < scenario.odometry.size() &&
           o.start_time_s + scenario.odometry[next_odom].t_s <= receive_s) {
      SpeedSample s = scenario.odometry[next_odom++];
      s.t_s += o.start_time_s;
      ROUGHLABEL_RETURN_IF_ERROR(bag->WriteOdometry(topics.odom, s, "odom"));
    }
    return Status::Ok();
  };

  std::ostringstream frames_csv;
  frames_csv << "index,stamp_s,capture_imu_s,sequence,robot_x,robot_y,robot_z,robot_yaw,"
                "robot_pitch,robot_roll,cam_x,cam_y,cam_z,cam_qw,cam_qx,cam_qy,cam_qz\n"
             << std::setprecision(17);
  int index = 0;
  for (const sim::CameraFrameTime& frame : scenario.frames) {
    if (frame.dropped) {
      ++summary.dropped_frames;
      continue;
    }
    const double stamp = o.start_time_s + frame.stamp_s;
    const double receive = o.start_time_s + frame.capture_s + o.camera_latency_s;
    ROUGHLABEL_RETURN_IF_ERROR(write_sensors_until(receive));
    auto t_render = std::chrono::steady_clock::now();
    sim::SimulatedFrame made = sim::MakeFrame(scenario, o.sim, renderer, &roughness, frame);
    if (o.truth_p2p_source == "depth") {
      ROUGHLABEL_ASSIGN_OR_RETURN(made.truth_class, DepthTruthClass(made.true_depth, o.sim));
    }
    const sim::FootprintImages footprint =
        sim::FootprintTruth(made.true_depth, K, made.world_from_cam, o.sim.label_rows, &centreline);
    ApplyLens(lens_maps, &made);  // after the truth: it is in the pinhole camera
    cv::Mat right_rgb;
    if (stereo) {
      right_rgb =
          ApplyLensToImage(lens_maps, renderer.Render(made.world_from_cam * left_from_right).rgb);
    }
    summary.render_s += Seconds(t_render);
    auto t_write = std::chrono::steady_clock::now();
    ROUGHLABEL_RETURN_IF_ERROR(
        WriteCameraImage(bag.get(), topics.image, stamp, made.rgb, o.image_encoding, receive));
    if (o.depth_output != "stereo") {
      ROUGHLABEL_RETURN_IF_ERROR(
          WriteDepth(bag.get(), topics.depth, stamp, made.depth, o, receive));
    }
    const std::string model =
        o.lens.IsIdentity() ? "plumb_bob" : geometry::DistortionModelName(o.lens.model);
    const std::vector<double> D = o.lens.IsIdentity() ? std::vector<double>(5, 0.0) : o.lens.coeffs;
    ROUGHLABEL_RETURN_IF_ERROR(bag->WriteCameraInfo(topics.camera_info, stamp, K.width, K.height,
                                                    K_matrix, P, "camera", receive, model, D));
    if (stereo) {
      ROUGHLABEL_RETURN_IF_ERROR(WriteCameraImage(bag.get(), o.right_image_topic, stamp, right_rgb,
                                                  o.image_encoding, receive));
      ROUGHLABEL_RETURN_IF_ERROR(bag->WriteCameraInfo(o.right_camera_info_topic, stamp, K.width,
                                                      K.height, K_matrix, P_right, "camera_right",
                                                      receive, model, D));
    }
    ROUGHLABEL_RETURN_IF_ERROR(
        io::WriteImageAtomic(class_dir + "/" + io::FrameFileName(index, ".png"), made.truth_class));
    ROUGHLABEL_RETURN_IF_ERROR(io::WriteImageAtomic(
        footprint_dir + "/" + io::FrameFileName(index, ".tiff"), footprint.distance_m));
    ROUGHLABEL_RETURN_IF_ERROR(io::WriteImageAtomic(
        range_dir + "/" + io::FrameFileName(index, ".tiff"), footprint.range_m));
    for (int v = 0; v < made.truth_class.rows; ++v) {
      const uint8_t* row = made.truth_class.ptr<uint8_t>(v);
      for (int u = 0; u < made.truth_class.cols; ++u) ++summary.truth_class_pixels[row[u]];
    }
    summary.write_s += Seconds(t_write);
    // The 3D truth at the exposure: robot pose (Z-Y-X Euler, world frame) and world_from_cam.
    const double g = std::clamp(frame.capture_s / scenario.vehicle.step_s, 0.0,
                                static_cast<double>(scenario.vehicle.size() - 1));
    const size_t k = static_cast<size_t>(std::lround(g));
    const Eigen::Quaterniond q(made.world_from_cam.linear());
    const Eigen::Vector3d c = made.world_from_cam.translation();
    frames_csv << index << ',' << stamp << ',' << o.start_time_s + frame.capture_s << ','
               << frame.sequence << ',' << scenario.vehicle.x_m[k] << ',' << scenario.vehicle.y_m[k]
               << ',' << scenario.vehicle.z_m[k] << ',' << scenario.vehicle.yaw_rad[k] << ','
               << scenario.vehicle.pitch_rad[k] << ',' << scenario.vehicle.roll_rad[k] << ','
               << c.x() << ',' << c.y() << ',' << c.z() << ',' << q.w() << ',' << q.x() << ','
               << q.y() << ',' << q.z() << '\n';
    ++index;
  }
  ROUGHLABEL_RETURN_IF_ERROR(write_sensors_until(1e300));
  summary.images = index;
  summary.imu_samples = static_cast<int>(scenario.imu.size());
  summary.odometry_samples = static_cast<int>(scenario.odometry.size());

  ROUGHLABEL_RETURN_IF_ERROR(io::WriteTrajectoryCsv(truth_dir + "/trajectory.csv", truth));
  // The surface under the robot at every IMU stamp (issue 17: what the IMU metric should
  // separate): at the robot origin and at the centres of the front and rear axles.
  std::string terrain = "t,surface,front_axle,rear_axle\n";
  const double half_base = 0.5 * o.sim.vehicle.wheelbase_m;
  char stamp[40];
  for (const PathSample& p : truth) {
    const double c = std::cos(p.theta_rad), sn = std::sin(p.theta_rad);
    std::snprintf(stamp, sizeof(stamp), "%.9f", p.t_s);
    terrain +=
        std::string(stamp) + ',' + sim::SurfaceName(scenario.world.SurfaceAt(p.x_m, p.y_m)) + ',' +
        sim::SurfaceName(scenario.world.SurfaceAt(p.x_m + half_base * c, p.y_m + half_base * sn)) +
        ',' +
        sim::SurfaceName(scenario.world.SurfaceAt(p.x_m - half_base * c, p.y_m - half_base * sn)) +
        '\n';
  }
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(truth_dir + "/terrain.csv", terrain));
  // The truth per frame: its own columns, not the frames.csv of a label directory.
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(truth_dir + "/frames.csv", frames_csv.str()));
  ROUGHLABEL_RETURN_IF_ERROR(
      io::SaveRig(scenario.true_rig, truth_dir + "/rig.yaml", Comment(o, "True rig")));
  ROUGHLABEL_RETURN_IF_ERROR(io::SaveRig(
      scenario.nominal_rig, dir + "/rig_nominal.yaml",
      Comment(o, "Nominal rig (cam_from_robot perturbed from the truth, time offset 0)")));
  auto t_close = std::chrono::steady_clock::now();
  ROUGHLABEL_RETURN_IF_ERROR(bag->Close());
  summary.write_s += Seconds(t_close);
  return Status::Ok();
}

}  // namespace

io::OutputLayout SimulationLayout() {
  io::OutputLayout layout;
  for (const char* f : {kSessionBag, "rig_nominal.yaml", "truth/rig.yaml", "truth/trajectory.csv",
                        "truth/frames.csv", "truth/terrain.csv"}) {
    layout.File(f);
  }
  layout.FrameFiles("truth/terrain_p2p_class", ".png");
  layout.FrameFiles(kTruthFootprintDir, ".tiff");
  layout.FrameFiles(kTruthRangeDir, ".tiff");
  return layout;
}

StatusOr<SimulationSummary> SimulateSession(const SimulationOptions& o) {
  namespace fs = std::filesystem;
  const auto t_start = std::chrono::steady_clock::now();
  ROUGHLABEL_RETURN_IF_ERROR(o.Check());
  ROUGHLABEL_RETURN_IF_ERROR(io::CheckWritableDirectory(o.out_dir, "`out_dir`"));
  const io::OutputLayout layout = SimulationLayout();
  ROUGHLABEL_ASSIGN_OR_RETURN(const io::OutputDirScan scan, io::ScanOutputDir(o.out_dir, layout));
  if (!o.overwrite && !scan.owned.empty()) {
    return Status::Error("`out_dir` " + o.out_dir + " holds a simulated session (" +
                         scan.owned.front() + (scan.owned.size() > 1 ? ", ..." : "") +
                         "); choose another --out or pass --overwrite (replaces only the "
                         "session's own files)");
  }
  SimulationSummary summary;
  summary.out_dir = o.out_dir;
  summary.bag_path = o.out_dir + "/" + kSessionBag;
  // Everything goes into a hidden folder inside DIR and is moved into place at the end: a
  // failure leaves DIR as it was (and removes it if this run made it).
  ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(o.out_dir));
  const std::string stage = o.out_dir + "/.simulate.tmp" + std::to_string(getpid());
  std::error_code ec;
  Status status = io::MakeDirectories(stage);
  if (status.ok()) status = WriteSession(o, stage, t_start, summary);
  if (status.ok() && o.overwrite) status = io::RemoveOwnedOutputs(o.out_dir, layout);
  if (status.ok()) status = io::MoveFilesInto(stage, o.out_dir);
  fs::remove_all(stage, ec);
  if (!status.ok()) {
    if (!scan.exists) fs::remove(o.out_dir, ec);  // only if empty
    // Name the files where they were going, not the staging folder.
    std::string message = status.message();
    for (size_t at = message.find(stage); at != std::string::npos; at = message.find(stage)) {
      message.replace(at, stage.size(), o.out_dir);
    }
    return Status::Error(message);
  }
  summary.bag_bytes = fs::file_size(summary.bag_path, ec);
  summary.total_s = Seconds(t_start);
  return summary;
}

std::string FormatSimulationSummary(const SimulationSummary& s) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2);
  out << "simulated " << s.duration_s << " s (seed " << s.seed << ") into " << s.out_dir << "\n";
  out << "  images " << s.images << " (dropped " << s.dropped_frames << "), imu " << s.imu_samples
      << ", odometry " << s.odometry_samples << "\n";
  out << "  path " << s.path_length_m << " m, speed mean " << s.mean_speed_mps * 3.6
      << " km/h, max " << s.max_speed_mps * 3.6 << " km/h, true time offset " << s.time_offset_s
      << " s\n";
  const int64_t total = s.truth_class_pixels[0] + s.truth_class_pixels[1] +
                        s.truth_class_pixels[2] + s.truth_class_pixels[3];
  out << "  truth p2p classes 0-3:";
  for (int c = 0; c < 4; ++c) {
    out << ' ' << (total > 0 ? 100.0 * s.truth_class_pixels[c] / total : 0.0) << '%';
  }
  out << " of " << total << " labelled pixels\n";
  out << "  bag " << s.bag_path << " (" << s.bag_bytes / 1e6 << " MB)\n";
  out << "  world " << s.world_cells << " fine cells; time: build " << s.build_s << " s, render "
      << s.render_s << " s, write " << s.write_s << " s, total " << s.total_s << " s\n";
  return out.str();
}

}  // namespace roughlabel::pipeline
