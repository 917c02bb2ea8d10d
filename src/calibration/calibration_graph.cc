// CalibrationGraph's validation, variables and parameter blocks (calibration_graph.h).
#include "calibration_graph.h"

#include <ceres/manifold.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "roughlabel/calibration/cost_functions.h"

namespace roughlabel::calibration::internal {
namespace {

std::unique_ptr<ceres::LossFunction> MakeLoss(const CalibrationOptions& o) {
  switch (o.loss) {
    case RobustLoss::kHuber:
      return std::make_unique<ceres::HuberLoss>(o.loss_scale);
    case RobustLoss::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(o.loss_scale);
    case RobustLoss::kNone:
      break;
  }
  return nullptr;
}

Status TrackKeyframeError(size_t track, int keyframe, int num_kf) {
  return Status::Error("track " + std::to_string(track) + " refers to keyframe " +
                       std::to_string(keyframe) + " of " + std::to_string(num_kf));
}

}  // namespace

RigBlock RigBlock::FromRobotFromCam(const Eigen::Isometry3d& robot_from_cam) {
  const Eigen::Quaterniond q(robot_from_cam.rotation());
  const Eigen::Vector3d p = robot_from_cam.translation();
  RigBlock b;
  b.values = {q.x(), q.y(), q.z(), q.w(), p.x(), p.y(), p.z()};
  return b;
}

Eigen::Quaterniond RigBlock::Rotation() const {
  const double* q = values.data() + kRigQuaternion;
  return Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized();
}

Eigen::Isometry3d RigBlock::RobotFromCam() const {
  Eigen::Isometry3d robot_from_cam = Eigen::Isometry3d::Identity();
  robot_from_cam.linear() = Rotation().toRotationMatrix();
  const double* p = values.data() + kRigPosition;
  robot_from_cam.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return robot_from_cam;
}

CalibrationGraph::CalibrationGraph(const CalibrationProblem& problem,
                                   const CalibrationOptions& options)
    : problem_(problem),
      options_(options),
      num_kf_(static_cast<int>(problem.keyframe_stamps_s.size())),
      loss_(MakeLoss(options)),
      solver_options_(options.ceres) {}

Status CalibrationGraph::Validate() const {
  if (num_kf_ < 3) {
    return Status::Error("calibration needs at least 3 keyframes, got " + std::to_string(num_kf_) +
                         ": record a longer session or lower the keyframe spacing");
  }
  if (problem_.motion.size() < 2) {
    return Status::Error("calibration needs IMU and odometry samples; none were given");
  }
  for (int k = 1; k < num_kf_; ++k) {
    if (!(problem_.keyframe_stamps_s[k] > problem_.keyframe_stamps_s[k - 1])) {
      return Status::Error("keyframe stamps must increase: keyframe " + std::to_string(k) +
                           " is not after keyframe " + std::to_string(k - 1) +
                           " (duplicate or out-of-order image stamps?)");
    }
  }
  if (options_.accelerometer_factor) {
    // The accelerometer measures gravity: a mean specific force far from g is no data (an
    // IMU message without linear_acceleration) or the wrong unit.
    double sum = 0.0;
    for (const MotionSample& m : problem_.motion) sum += m.specific_force_mps2.norm();
    const double mean = sum / problem_.motion.size();
    if (!(std::abs(mean - options_.gravity_mps2) < 0.2 * options_.gravity_mps2)) {
      return Status::Error("the accelerometer's mean specific force is " + std::to_string(mean) +
                           " m/s^2, not gravity (" + std::to_string(options_.gravity_mps2) +
                           "): the IMU messages carry no linear_acceleration or use another "
                           "unit; calibrate with --calib_accelerometer=false");
    }
  }
  if (!(problem_.camera.fx > 0 && problem_.camera.fy > 0)) {
    return Status::Error("calibration needs camera intrinsics (fx, fy > 0)");
  }
  for (size_t t = 0; t < problem_.tracks.size(); ++t) {
    for (const TrackObservation& o : problem_.tracks[t].observations) {
      if (o.keyframe < 0 || o.keyframe >= num_kf_)
        return TrackKeyframeError(t, o.keyframe, num_kf_);
    }
  }
  return Status::Ok();
}

Status CalibrationGraph::InitialiseVariables(const WarmStart* warm) {
  const Rig& rig0 = problem_.initial_rig;
  dr_ = DeadReckoningTable(problem_.motion);
  offset0_ = rig0.time_offset_s;
  offset_prior_ =
      std::isnan(problem_.prior_time_offset_s) ? offset0_ : problem_.prior_time_offset_s;
  robot_from_cam_prior_ = rig0.cam_from_robot.inverse();
  imu_position_robot_ = rig0.imu_from_robot.inverse().translation();
  // Keyframe poses and IMU velocities from dead reckoning (the velocity along the heading).
  kf_time_.resize(num_kf_);
  keyframes_.resize(num_kf_);
  for (int k = 0; k < num_kf_; ++k) {
    kf_time_[k] = problem_.keyframe_stamps_s[k] + offset0_;
    const PathSample p = dr_.PoseAt(kf_time_[k]);
    keyframes_[k].pose = {p.x_m, p.y_m, p.theta_rad};
    const double v = dr_.MotionAt(kf_time_[k]).speed_mps;
    keyframes_[k].velocity = {v * std::cos(p.theta_rad), v * std::sin(p.theta_rad), 0.0};
  }
  const Eigen::Isometry3d robot_from_cam_init = warm ? warm->robot_from_cam : robot_from_cam_prior_;
  global_.rig = RigBlock::FromRobotFromCam(robot_from_cam_init);
  global_.offset = offset0_;
  if (warm != nullptr) {
    CHECK_EQ(warm->poses.size(), keyframes_.size());
    for (int k = 0; k < num_kf_; ++k) {
      keyframes_[k].pose = warm->poses[k];
      keyframes_[k].tilt = warm->tilts[k];
      if (!warm->velocities.empty()) keyframes_[k].velocity = warm->velocities[k];
    }
    global_.motion.values = warm->motion;
    global_.tilt_bias = warm->tilt_bias;
    global_.accel_bias = warm->accel_bias;
  }
  // Landmarks: the first observation with depth back-projected (or the warm start's).
  const PinholeCamera& cam = problem_.camera;
  landmarks_.reserve(problem_.tracks.size());
  for (size_t t = 0; t < problem_.tracks.size(); ++t) {
    const Track& track = problem_.tracks[t];
    if (track.observations.size() < 2) continue;
    const auto first = std::find_if(
        track.observations.begin(), track.observations.end(),
        [](const TrackObservation& o) { return std::isfinite(o.depth_m) && o.depth_m > 0; });
    if (first == track.observations.end()) continue;  // no depth anywhere: cannot be initialised
    const double z = first->depth_m;
    const Eigen::Vector3d pc((first->pixel.x() - cam.cx - cam.tx) / cam.fx * z,
                             (first->pixel.y() - cam.cy - cam.ty) / cam.fy * z, z);
    const Eigen::Vector3d pr = robot_from_cam_init * pc;
    const KeyframeState& kf = keyframes_[first->keyframe];
    const Eigen::Vector3d pw = BodyAttitude(kf.pose.data(), kf.tilt.data()) * pr +
                               Eigen::Vector3d(kf.pose[kPoseX], kf.pose[kPoseY], kf.tilt[kTiltZ]);
    LandmarkBlock l;
    l.position = {pw.x(), pw.y(), pw.z()};
    if (warm != nullptr && t < warm->landmarks.size() && std::isfinite(warm->landmarks[t][0])) {
      l.position = warm->landmarks[t];
    }
    l.track = static_cast<int>(t);
    landmarks_.push_back(l);
  }
  if (landmarks_.empty()) {
    return Status::Error(
        "no feature track with depth was seen in two keyframes: the images have no trackable "
        "texture, the depth topic is empty, or the keyframes are too far apart");
  }
  return Status::Ok();
}

void CalibrationGraph::AddParameterBlocks() {
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  if (options_.shared_frame_carry) problem_options.evaluation_callback = &carry_;
  problem_graph_ = std::make_unique<ceres::Problem>(problem_options);
  ceres::Problem& pb = *problem_graph_;
  pb.AddParameterBlock(global_.rig.data(), kRigSize, NewRigManifold());
  pb.AddParameterBlock(&global_.offset, kOffsetSize);
  pb.SetParameterLowerBound(&global_.offset, 0, offset_prior_ - options_.max_time_offset_s);
  pb.SetParameterUpperBound(&global_.offset, 0, offset_prior_ + options_.max_time_offset_s);
  double* motion = global_.motion.data();
  pb.AddParameterBlock(motion, kMotionSize);
  if (!options_.estimate_speed_scale && !options_.estimate_gyro_bias) {
    pb.SetParameterBlockConstant(motion);
  } else if (!options_.estimate_speed_scale || !options_.estimate_gyro_bias) {
    const int fixed = options_.estimate_speed_scale ? kYawRateBias : kSpeedScale;
    pb.SetManifold(motion, new ceres::SubsetManifold(kMotionSize, {fixed}));
  }
  for (KeyframeState& kf : keyframes_) pb.AddParameterBlock(kf.pose.data(), kPoseSize);
  for (KeyframeState& kf : keyframes_) {
    pb.AddParameterBlock(kf.tilt.data(), kTiltSize);
    if (!options_.estimate_body_tilt) pb.SetParameterBlockConstant(kf.tilt.data());
  }
  pb.AddParameterBlock(global_.tilt_bias.data(), kTiltBiasSize);
  if (!options_.estimate_body_tilt) pb.SetParameterBlockConstant(global_.tilt_bias.data());
}

}  // namespace roughlabel::calibration::internal
