#include "label_signals.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <vector>

#include "frame_rectification.h"
#include "label_job_pool.h"
#include "label_out_folder.h"
#include "label_outputs.h"
#include "label_p2p.h"
#include "roughlabel/core/options_check.h"
#include "roughlabel/core/stopwatch.h"
#include "roughlabel/io/bag_reader.h"
#include "roughlabel/io/calibration_verdict.h"
#include "roughlabel/io/files.h"
#include "roughlabel/io/label_layout.h"
#include "roughlabel/io/rig_io.h"
#include "roughlabel/io/session_inputs.h"
#include "roughlabel/labeling/frame_labeler.h"
#include "roughlabel/labeling/render.h"
#include "roughlabel/pipeline/extract_frames.h"
#include "roughlabel/pointcloud/depth_fusion.h"
#include "roughlabel/pointcloud/roughness.h"
#include "stereo_frames.h"

namespace roughlabel::pipeline::internal {

// The options that can be refused before the bag is opened.
Status CheckOptions(const LabelOptions& o) {
  if (o.bag_path.empty()) return Status::Error("`bag_path` is required (a ROS1 bag)");
  if (o.out_dir.empty()) return Status::Error("`out_dir` is required (the output directory)");
  ROUGHLABEL_RETURN_IF_ERROR(o.Check());
  if (o.p2p && o.no_images) return Status::Error("`p2p` needs the camera; drop `no_images`");
  if (!o.frames_dir.empty() && o.no_images) {
    return Status::Error("`frames_dir` holds camera frames; drop it or `no_images`");
  }
  return Status::Ok();
}

namespace {

// A calibration `label` may use: not one `calibrate` marked failed, with finite values and
// standard deviations.
Status CheckCalibrationUsable(const std::string& path, const Rig& cal) {
  const std::string where = "`calibration_path` " + path;
  ROUGHLABEL_ASSIGN_OR_RETURN(const io::CalibrationVerdict v, io::ReadCalibrationVerdict(path));
  if (!v.verdict.empty() && v.verdict != io::kCalibrationUsable) {
    return Status::Error(where + " is not usable (calibrate's verdict: " + v.verdict +
                         "); fix the cause and run `roughlabel calibrate` again, or label "
                         "with the nominal rig alone");
  }
  if (!v.non_finite_std_devs.empty()) {
    return Status::Error(where + " has a non-finite standard deviation for " +
                         v.non_finite_std_devs.front() +
                         ": the solve did not determine it; run `roughlabel calibrate` again");
  }
  if (!std::isfinite(cal.time_offset_s) || !cal.cam_from_robot.matrix().allFinite() ||
      !cal.imu_from_robot.matrix().allFinite()) {
    return Status::Error(where +
                         " has a NaN or infinite time_offset_s, cam_from_robot or "
                         "imu_from_robot; run `roughlabel calibrate` again");
  }
  return Status::Ok();
}

}  // namespace

// The rig file, the calibration's extrinsics and time offset over it, the topic overrides.
Status LoadRig(const LabelOptions& o, Rig* rig) {
  if (!o.rig_path.empty()) {
    ROUGHLABEL_ASSIGN_OR_RETURN(*rig, io::LoadRig(o.rig_path));
  } else if (!o.no_images) {
    return Status::Error(
        "`rig_path` is required (a rig YAML, SPEC §2, e.g. configs/rig_sim.yaml); "
        "only `no_images` runs without one");
  }
  if (!o.calibration_path.empty()) {
    auto cal = io::LoadRig(o.calibration_path);
    if (!cal.ok()) return cal.status().WithContext("`calibration_path`");
    ROUGHLABEL_RETURN_IF_ERROR(CheckCalibrationUsable(o.calibration_path, *cal));
    rig->cam_from_robot = cal->cam_from_robot;
    rig->imu_from_robot = cal->imu_from_robot;
    rig->time_offset_s = cal->time_offset_s;
  }
  io::ApplyTopicOverrides(o.topics_override, &rig->topics);
  return Status::Ok();
}

namespace {

// Drops the non-finite samples (counted in the summary) and refuses a stream with too many,
// a stamp jump, stamps that do not advance, or an IMU whose gravity the rig does not put on
// robot +z.
Status CheckStreams(const LabelOptions& o, Session* s, LabelSummary* summary) {
  const RigTopics& t = s->rig.topics;
  summary->imu_health = trajectory::DropNonFiniteImu(&s->imu);
  summary->odom_health = trajectory::DropNonFiniteSpeed(&s->odom);
  ROUGHLABEL_RETURN_IF_ERROR(trajectory::CheckStreamHealth(
      summary->imu_health, "IMU topic " + t.imu + " in " + o.bag_path, true, o.streams));
  ROUGHLABEL_RETURN_IF_ERROR(trajectory::CheckStreamHealth(
      summary->odom_health, "odometry topic " + t.odom + " in " + o.bag_path, true, o.streams));
  summary->imu_gravity =
      imu::MeasureGravityDirection(s->imu, s->rig.imu_from_robot.linear().transpose());
  return imu::CheckImuMounting(summary->imu_gravity,
                               "IMU topic " + t.imu + " in " + o.bag_path + " with rig " +
                                   (o.calibration_path.empty() ? o.rig_path : o.calibration_path),
                               o.imu_mounting);
}

}  // namespace

Status ReadSignals(const LabelOptions& o, const io::BagReader& bag, Session* s,
                   LabelSummary* summary) {
  const RigTopics& t = s->rig.topics;
  ROUGHLABEL_ASSIGN_OR_RETURN(s->imu, bag.ReadImu(t.imu, &summary->imu_stamps));
  ROUGHLABEL_ASSIGN_OR_RETURN(s->odom, bag.ReadSpeed(t.odom, &summary->odom_stamps));
  ROUGHLABEL_RETURN_IF_ERROR(CheckStreams(o, s, summary));
  if (s->imu.size() < 2) {
    return Status::Error("IMU topic " + t.imu + " in " + o.bag_path + " has " +
                         std::to_string(s->imu.size()) +
                         " messages; labeling needs at least 2 (check --topic_imu)");
  }
  if (s->odom.empty()) {
    return Status::Error("odometry topic " + t.odom + " in " + o.bag_path +
                         " has no messages; the forward speed comes from it (check --topic_odom)");
  }
  summary->imu_samples = static_cast<int>(s->imu.size());
  summary->odom_samples = static_cast<int>(s->odom.size());
  summary->duration_s = s->imu.back().t_s - s->imu.front().t_s;
  return Status::Ok();
}

namespace {

// The --trajectory resampled at the IMU stamps; `first` is the first stamp it covers.
StatusOr<Path> ResampledTrajectory(const LabelOptions& o, const std::vector<double>& stamps,
                                   size_t* first) {
  auto traj = io::ReadTrajectoryCsv(o.trajectory_path);
  if (!traj.ok()) return traj.status().WithContext("`trajectory_path`");
  int first_kept = -1;
  auto path = trajectory::ResampleTrajectory(*traj, stamps, &first_kept);
  if (!path.ok()) return path.status().WithContext("`trajectory_path` " + o.trajectory_path);
  if (path->size() < 2) {
    return Status::Error(
        "`trajectory_path` " + o.trajectory_path + " spans " + std::to_string(traj->front().t_s) +
        ".." + std::to_string(traj->back().t_s) + " s, which does not overlap the IMU stamps " +
        std::to_string(stamps.front()) + ".." + std::to_string(stamps.back()) +
        " s (is it on the same clock?)");
  }
  *first = static_cast<size_t>(first_kept);
  return path;
}

}  // namespace

// a, the metric, speed and yaw rate at the IMU stamps, and the path: dead reckoning (eq.
// 4.1) or the given trajectory; the signals are cut to the samples the path covers.
Status ComputePath(const LabelOptions& o, Session* s, LabelSummary* summary) {
  const Eigen::Matrix3d robot_from_imu = s->rig.imu_from_robot.linear().transpose();
  std::vector<double> a = imu::VerticalAcceleration(s->imu, robot_from_imu, s->rig.gravity_mps2);
  std::vector<double> stamps(s->imu.size());
  for (size_t i = 0; i < s->imu.size(); ++i) stamps[i] = s->imu[i].t_s;
  imu::ImuMetricOptions metric_options = o.metric;
  metric_options.sample_rate_hz = summary->imu_sample_rate_hz = imu::MedianSampleRateHz(stamps);
  auto metric = imu::RoughnessMetric(a, metric_options);
  if (!metric.ok()) {
    return InField("metric", metric.status()).WithContext("IMU topic " + s->rig.topics.imu);
  }
  std::vector<double> yaw = o.yaw_rate_source == YawRateSource::kGyro
                                ? imu::RobotYawRate(s->imu, robot_from_imu)
                                : trajectory::InterpolateYawRate(s->odom, stamps);
  std::vector<double> speed = trajectory::InterpolateSpeed(s->odom, stamps);
  if (o.speed_normalization.enabled) {
    const imu::SpeedNormalizationOptions& n = o.speed_normalization;
    if (n.exponent) {
      summary->speed_exponent = *n.exponent;
    } else {
      auto fit = imu::FitSpeedExponent(*metric, speed, n.min_speed_mps);
      if (!fit.ok()) {
        return InField("speed_normalization", fit.status())
            .WithContext("odometry topic " + s->rig.topics.odom);
      }
      summary->speed_fit = *fit;
      summary->speed_exponent = fit->exponent;
    }
    *metric = imu::NormalizeBySpeed(*metric, speed, summary->speed_exponent, n.min_speed_mps,
                                    n.reference_speed_mps);
  }
  size_t first = 0;
  if (o.trajectory_path.empty()) {
    ROUGHLABEL_ASSIGN_OR_RETURN(s->path, trajectory::DeadReckon(stamps, speed, yaw));
  } else {
    ROUGHLABEL_ASSIGN_OR_RETURN(s->path, ResampledTrajectory(o, stamps, &first));
  }
  const size_t n = s->path.size();
  s->a.assign(a.begin() + first, a.begin() + first + n);
  s->metric.assign(metric->begin() + first, metric->begin() + first + n);
  s->speed.assign(speed.begin() + first, speed.begin() + first + n);
  s->yaw_rate.assign(yaw.begin() + first, yaw.begin() + first + n);
  for (size_t i = 1; i < n; ++i) {
    summary->path_length_m +=
        std::hypot(s->path[i].x_m - s->path[i - 1].x_m, s->path[i].y_m - s->path[i - 1].y_m);
  }
  return Status::Ok();
}

namespace {

// "calibration/trajectory.csv" for ".../run_1/calibration/trajectory.csv": a plot title that
// names the file without making the image depend on where the folders are.
std::string ShortPath(const std::string& path) {
  const std::filesystem::path p(path);
  const std::filesystem::path parent = p.parent_path().filename();
  return (parent.empty() ? p.filename() : parent / p.filename()).generic_string();
}

}  // namespace

Status WriteSignalOutputs(const LabelOptions& o, const io::LabelLayout& out, const Session& s) {
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteTrajectoryCsv(out.Path(io::kPathCsv), s.path));
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(
      out.Path(io::kMetricCsv), MetricCsv(s.path, s.a, s.metric, s.speed, s.yaw_rate, o.classes)));
  if (!o.write_plots) return Status::Ok();
  ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(out.Path(io::kPlotsDir)));
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteImageAtomic(
      out.PlotPath(io::kImuSignalPlot),
      SignalPlot(s.path, s.a, s.metric, s.speed, o.metric, o.speed_normalization, o.classes)));
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteImageAtomic(
      out.PlotPath(io::kPathPlot),
      labeling::RenderPathPlot(s.path, o.trajectory_path.empty()
                                           ? "dead-reckoned path (eq. 4.1), start green, end red"
                                           : "trajectory " + ShortPath(o.trajectory_path))));
  return Status::Ok();
}

}  // namespace roughlabel::pipeline::internal
