#include "roughlabel/calibration/session_front_end.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <utility>

#include "roughlabel/core/options_check.h"

namespace roughlabel::calibration {
namespace {

std::string Num(double x, int precision) {
  std::ostringstream s;
  s << std::setprecision(precision) << x;
  return s.str();
}

}  // namespace

Status FrontEndOptions::Check() const {
  ROUGHLABEL_RETURN_IF_ERROR(InField("features", features.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(InField("keyframes", keyframes.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(InField("search", search.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(InField("ground", ground.Check()));
  ROUGHLABEL_CHECK_FIELD(std::isnan(initial_time_offset_s) || std::isfinite(initial_time_offset_s),
                         "initial_time_offset_s", "finite or NaN (the rig's)",
                         initial_time_offset_s);
  ROUGHLABEL_CHECK_FIELD(frame_step >= 1, "frame_step", ">= 1", frame_step);
  ROUGHLABEL_CHECK_FIELD(max_frames >= 0, "max_frames", ">= 0 (0 = all)", max_frames);
  ROUGHLABEL_RETURN_IF_ERROR(
      AllInRange({{"min_duration_s", min_duration_s, 0, 86400, "s"},
                  {"min_moving_speed_mps", min_moving_speed_mps, 0, 100, "m/s"}}));
  ROUGHLABEL_CHECK_FIELD(min_keyframes >= 0, "min_keyframes", ">= 0", min_keyframes);
  ROUGHLABEL_CHECK_FIELD(min_tracks >= 0, "min_tracks", ">= 0", min_tracks);
  return Status::Ok();
}

Status CheckSensorStreams(const SessionInputs& in) {
  if (in.imu.size() < 2) {
    return Status::Error("topic " + in.rig.topics.imu +
                         " has fewer than 2 IMU messages; check topics.imu or --topic_imu");
  }
  if (in.speed.size() < 2) {
    return Status::Error("topic " + in.rig.topics.odom +
                         " has fewer than 2 odometry messages; check topics.odom or --topic_odom");
  }
  return Status::Ok();
}

StatusOr<SessionFrontEnd> SessionFrontEnd::Create(SessionInputs in, const FrontEndOptions& o) {
  ROUGHLABEL_RETURN_IF_ERROR(o.Check());
  ROUGHLABEL_RETURN_IF_ERROR(CheckSensorStreams(in));
  if (!std::isfinite(in.rig.time_offset_s) || !in.rig.cam_from_robot.matrix().allFinite() ||
      !in.rig.imu_from_robot.matrix().allFinite()) {
    return Status::Error(
        "the nominal rig's time_offset_s, cam_from_robot or imu_from_robot is "
        "NaN or infinite; calibration starts from them: set finite values");
  }
  const std::vector<ImuSample>& imu = in.imu;
  const std::vector<SpeedSample>& speed = in.speed;
  const double duration =
      std::min(imu.back().t_s, speed.back().t_s) - std::max(imu.front().t_s, speed.front().t_s);
  if (duration < o.min_duration_s) {
    return Status::Error("the IMU and odometry overlap for only " + Num(duration, 4) +
                         " s; calibration needs at least " + Num(o.min_duration_s, 4) +
                         " s of driving with turns and speed changes");
  }
  double max_speed = 0.0;
  for (const SpeedSample& v : speed) max_speed = std::max(max_speed, std::abs(v.speed_mps));
  if (max_speed < o.min_moving_speed_mps) {
    return Status::Error("the vehicle never moves (largest speed on " + in.rig.topics.odom +
                         " is " + Num(max_speed, 3) +
                         " m/s): nothing can be calibrated from a standing vehicle");
  }
  // Times relative to the first IMU stamp; the caller adds t_base_s() back on output.
  const double t_base = imu.front().t_s;
  std::vector<MotionSample> motion =
      MotionFromSensors(imu, speed, in.rig.imu_from_robot.inverse().rotation());
  for (MotionSample& m : motion) m.t_s -= t_base;
  SessionFrontEnd front_end(std::move(in), o, t_base, std::move(motion));
  front_end.summary_.duration_s = duration;
  return front_end;
}

SessionFrontEnd::SessionFrontEnd(SessionInputs inputs, const FrontEndOptions& options,
                                 double t_base_s, std::vector<MotionSample> motion)
    : in_(std::move(inputs)),
      options_(options),
      t_base_s_(t_base_s),
      motion_(std::move(motion)),
      dr_(motion_),
      tracker_(options.features) {}

void SessionFrontEnd::FeedFrame(const cv::Mat& image, const cv::Mat& depth, double stamp_s,
                                int index) {
  const int n = frames_seen_++;
  if (options_.frame_step > 1 && n % options_.frame_step != 0) return;
  if (options_.max_frames > 0 && static_cast<int>(frames_.size()) >= options_.max_frames) return;
  if (!depth.empty()) ++summary_.frames_with_depth;
  frames_.push_back(tracker_.Process(image, depth, stamp_s - t_base_s_, index));
  if (options_.fit_ground_planes && !depth.empty()) {
    const auto g = FitGroundPlane(depth, in_.camera, options_.ground);
    if (g.has_value()) planes_[static_cast<int>(frames_.size()) - 1] = *g;
  }
}

Status SessionFrontEnd::EndFrames() {
  summary_.frames = static_cast<int>(frames_.size());
  summary_.tracker = tracker_.stats();
  summary_.tracks = tracker_.stats().detected;
  if (frames_.size() < 3) {
    return Status::Error("only " + std::to_string(frames_.size()) + " images on " +
                         in_.rig.topics.image + "; check topics.image or --topic_image");
  }
  if (summary_.frames_with_depth == 0) {
    return Status::Error("no depth image pairs with the images on " + in_.rig.topics.depth +
                         "; check topics.depth or --topic_depth");
  }
  // The robot's yaw between consecutive images, for the coarse time-offset search.
  image_yaw_.clear();
  const Eigen::Matrix3d robot_from_cam = in_.rig.cam_from_robot.inverse().rotation();
  for (size_t i = 0; i + 1 < frames_.size(); ++i) {
    Eigen::Isometry3d rel;
    int inliers = 0;
    if (RelativeCameraPose(frames_[i], frames_[i + 1], in_.camera, &rel, &inliers)) {
      image_yaw_.push_back({frames_[i].stamp_s, frames_[i + 1].stamp_s,
                            RobotYawIncrement(rel.rotation(), robot_from_cam)});
    }
  }
  summary_.image_yaw_samples = static_cast<int>(image_yaw_.size());
  return Status::Ok();
}

StatusOr<double> SessionFrontEnd::InitialTimeOffset() {
  const double prior_s = in_.rig.time_offset_s;
  if (!options_.coarse_time_offset_search) {
    return std::isnan(options_.initial_time_offset_s) ? prior_s : options_.initial_time_offset_s;
  }
  TimeOffsetSearchOptions so = options_.search;
  so.min_offset_s += prior_s;
  so.max_offset_s += prior_s;
  ROUGHLABEL_ASSIGN_OR_RETURN(const TimeOffsetSearchResult found,
                              CoarseTimeOffsetSearch(image_yaw_, dr_, so));
  summary_.coarse_time_offset_s = found.time_offset_s;
  summary_.coarse_correlation = found.correlation;
  return found.time_offset_s;
}

void SessionFrontEnd::MeasureNoise(CalibrationProblem* problem) {
  if (const auto noise = EstimateSpeedNoise(in_.speed)) {
    summary_.speed_noise = *noise;
    summary_.speed_noise_used = options_.use_measured_speed_noise;
    if (summary_.speed_noise_used) problem->speed_noise_density = noise->density;
  }
  if (const auto noise = EstimateGyroNoise(in_.imu)) {
    summary_.gyro_noise = *noise;
    summary_.gyro_noise_used = options_.use_measured_gyro_noise;
    if (summary_.gyro_noise_used) problem->gyro_noise_density = noise->density;
  }
}

StatusOr<CalibrationProblem> SessionFrontEnd::BuildProblem() {
  if (summary_.tracks < options_.min_tracks) {
    return Status::Error("the images on " + in_.rig.topics.image + " gave only " +
                         std::to_string(summary_.tracks) +
                         " feature tracks: no texture to calibrate against (or wrong topic)");
  }
  ROUGHLABEL_ASSIGN_OR_RETURN(const double offset0_s, InitialTimeOffset());
  std::vector<double> stamps;
  stamps.reserve(frames_.size());
  for (const TrackedFrame& f : frames_) stamps.push_back(f.stamp_s);
  keyframes_ = SelectKeyframes(stamps, dr_, offset0_s, options_.keyframes);
  summary_.keyframes = static_cast<int>(keyframes_.size());
  if (summary_.keyframes < options_.min_keyframes) {
    // A keyframe is taken at least every max_interval_s: few keyframes means few images or
    // images over a short time.
    const double span = stamps.back() - stamps.front();
    return Status::Error("only " + std::to_string(summary_.keyframes) + " keyframes (need " +
                         std::to_string(options_.min_keyframes) + ") from " +
                         std::to_string(stamps.size()) + " images on " + in_.rig.topics.image +
                         " spanning " + Num(span, 4) +
                         " s: calibration needs images over at least " +
                         Num(options_.min_keyframes * options_.keyframes.max_interval_s, 4) +
                         " s of driving (check frame_step / max_frames and the image topic)");
  }
  CalibrationProblem problem;
  problem.camera = in_.camera;
  problem.motion = motion_;
  MeasureNoise(&problem);
  for (int k : keyframes_) problem.keyframe_stamps_s.push_back(stamps[k]);
  problem.tracks = TracksAtKeyframes(frames_, keyframes_, options_.keyframes.max_track_keyframes);
  summary_.tracks_used = static_cast<int>(problem.tracks.size());
  for (size_t k = 0; k < keyframes_.size(); ++k) {
    const auto it = planes_.find(keyframes_[k]);
    if (it == planes_.end()) continue;
    GroundPlaneMeasurement g = it->second;
    g.keyframe = static_cast<int>(k);
    problem.ground_planes.push_back(g);
  }
  summary_.ground_planes = static_cast<int>(problem.ground_planes.size());
  problem.initial_rig = in_.rig;
  problem.initial_rig.time_offset_s = offset0_s;
  problem.prior_time_offset_s = in_.rig.time_offset_s;
  return problem;
}

}  // namespace roughlabel::calibration
