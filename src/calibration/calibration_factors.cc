// CalibrationGraph's factors (calibration_graph.h): visual, motion between keyframes, priors.
#include <glog/logging.h>

#include <algorithm>
#include <cmath>

#include "calibration_graph.h"
#include "roughlabel/calibration/cost_functions.h"
#include "roughlabel/calibration/inertial_cost.h"
#include "roughlabel/calibration/preintegration.h"
#include "roughlabel/calibration/sensor_noise.h"

namespace roughlabel::calibration::internal {

Status CalibrationGraph::AddVisualFactors() {
  ceres::Problem& pb = *problem_graph_;
  for (int k = 0; options_.shared_frame_carry && k < num_kf_; ++k) {
    KeyframeState& kf = keyframes_[k];
    const FrameTiming timing{&dr_, problem_.keyframe_stamps_s[k], kf_time_[k]};
    CHECK_EQ(carry_.AddFrame(
                 {timing, kf.pose.data(), &global_.offset, global_.motion.data(), kf.tilt.data()}),
             k);
  }
  for (size_t l = 0; l < landmarks_.size(); ++l) {
    LandmarkBlock& landmark = landmarks_[l];
    const Track& track = problem_.tracks[landmark.track];
    // Observations that survive the initial-depth check (one the initial guess puts behind or
    // right in front of the camera would stop the solver); a landmark needs two of them.
    std::vector<const TrackObservation*> usable;
    for (const TrackObservation& o : track.observations) {
      KeyframeState& kf = keyframes_[o.keyframe];
      const FrameTiming timing{&dr_, problem_.keyframe_stamps_s[o.keyframe], kf_time_[o.keyframe]};
      if (LandmarkInCamera<double>(timing, kf.pose.data(), global_.rig.data(), &global_.offset,
                                   landmark.position.data(), global_.motion.data(), kf.tilt.data())
              .z() < options_.min_initial_depth_m) {
        ++result_.num_observations_skipped;
        continue;
      }
      usable.push_back(&o);
    }
    if (usable.size() < 2) continue;
    landmark.used = true;
    for (const TrackObservation* op : usable) {
      const TrackObservation& o = *op;
      VisualObservation v;
      KeyframeState& kf = keyframes_[o.keyframe];
      v.landmark = static_cast<int>(l);
      v.params = {kf.pose.data(),           global_.rig.data(),    &global_.offset,
                  landmark.position.data(), global_.motion.data(), kf.tilt.data()};
      const FrameTiming timing{&dr_, problem_.keyframe_stamps_s[o.keyframe], kf_time_[o.keyframe]};
      v.reprojection =
          options_.shared_frame_carry
              ? static_cast<ceres::CostFunction*>(new CarriedReprojectionCost(
                    &carry_, o.keyframe, problem_.camera, o.pixel, options_.pixel_sigma_px))
              : ReprojectionCost::Create(timing, problem_.camera, o.pixel, options_.pixel_sigma_px);
      v.reprojection_id = pb.AddResidualBlock(v.reprojection, loss_.get(), v.params);
      ++result_.num_observations;
      if (options_.use_depth_factors && std::isfinite(o.depth_m) && o.depth_m > 0) {
        v.depth_sigma_m =
            DepthSigma(o.depth_m, options_.depth_sigma0_m, options_.depth_sigma_per_m2);
        v.depth = options_.shared_frame_carry
                      ? static_cast<ceres::CostFunction*>(
                            new CarriedDepthCost(&carry_, o.keyframe, o.depth_m, v.depth_sigma_m))
                      : DepthCost::Create(timing, o.depth_m, v.depth_sigma_m);
        v.depth_id = pb.AddResidualBlock(v.depth, loss_.get(), v.params);
      }
      visual_.push_back(std::move(v));
    }
  }
  if (std::none_of(landmarks_.begin(), landmarks_.end(),
                   [](const LandmarkBlock& l) { return l.used; })) {
    return Status::Error(
        "no landmark is in front of the camera in two keyframes at the initial guess: check "
        "the rig's cam_from_robot (is the camera looking forward?)");
  }
  return Status::Ok();
}

// Dead-reckoning and body-tilt factors between consecutive keyframes, from one increment; with
// the body tilt the gyro rotation in place of the dead-reckoning heading and the first-order
// roll and pitch; with the accelerometer its factor in place of the height increment.
void CalibrationGraph::AddMotionFactors() {
  for (int k = 0; k + 1 < num_kf_; ++k) AddDeadReckoningAndTilt(k);
}

void CalibrationGraph::AddDeadReckoningAndTilt(int k) {
  ceres::Problem& pb = *problem_graph_;
  KeyframeState& a = keyframes_[k];
  KeyframeState& b = keyframes_[k + 1];
  const PlanarIncrement<double> measured = DeadReckonedIncrement(dr_, kf_time_[k], kf_time_[k + 1]);
  DeadReckoningIncrement inc;
  inc.dx_m = measured.dx_m;
  inc.dy_m = measured.dy_m;
  inc.dtheta_rad = measured.dtheta_rad;
  inc.dt_s = kf_time_[k + 1] - kf_time_[k];
  const double dist = std::hypot(inc.dx_m, inc.dy_m);
  inc.sigma_theta_rad =
      std::max(options_.dr_min_sigma_rad, options_.dr_yaw_rate_sigma_radps * inc.dt_s);
  inc.sigma_along_m = IntegratedNoiseSigma(
      problem_.speed_noise_density, options_.dr_speed_sigma_mps, inc.dt_s, options_.dr_min_sigma_m);
  inc.sigma_across_m = std::max(options_.dr_min_sigma_m, 0.5 * dist * inc.sigma_theta_rad);
  const bool gyro_rotation = options_.estimate_body_tilt && options_.gyro_rotation_factor;
  inc.use_heading = !gyro_rotation;
  pb.AddResidualBlock(DeadReckoningCost::Create(inc), nullptr, a.pose.data(), b.pose.data(),
                      global_.motion.data());
  if (!options_.estimate_body_tilt) return;
  if (gyro_rotation) {
    GyroRotationIncrement rot;
    rot.a_from_b = dr_.GyroRotation(kf_time_[k], kf_time_[k + 1]);
    rot.dt_s = inc.dt_s;
    rot.sigma_rad =
        IntegratedNoiseSigma(problem_.gyro_noise_density, options_.gyro_rate_sigma_radps, inc.dt_s,
                             options_.gyro_min_sigma_rad);
    pb.AddResidualBlock(GyroRotationCost::Create(rot), nullptr, a.pose.data(), b.pose.data(),
                        a.tilt.data(), b.tilt.data(), global_.tilt_bias.data(),
                        global_.motion.data());
  }
  TiltIncrement tilt;
  tilt.use_tilt = !gyro_rotation;
  tilt.gyro_integral_rad = dr_.GyroIntegral(kf_time_[k], kf_time_[k + 1]);
  tilt.dx_m = inc.dx_m;
  tilt.dt_s = inc.dt_s;
  tilt.sigma_tilt_rad =
      std::max(options_.tilt_min_sigma_rad, options_.tilt_rate_sigma_radps * inc.dt_s);
  tilt.sigma_height_m = options_.height_sigma_m + options_.height_sigma_per_m * std::abs(inc.dx_m);
  tilt.use_height = !options_.accelerometer_factor;
  if (tilt.use_tilt || tilt.use_height) {
    pb.AddResidualBlock(TiltIncrementCost::Create(tilt), nullptr, a.tilt.data(), b.tilt.data(),
                        global_.tilt_bias.data());
  }
  if (options_.accelerometer_factor) AddInertial(k, inc.dt_s);
}

void CalibrationGraph::AddInertial(int k, double dt_s) {
  KeyframeState& a = keyframes_[k];
  KeyframeState& b = keyframes_[k + 1];
  InertialIncrement in;
  in.preintegration = PreintegrateImu(dr_, kf_time_[k], kf_time_[k + 1]);
  in.imu_position_robot = imu_position_robot_;
  in.gravity_mps2 = options_.gravity_mps2;
  const double q = options_.accel_noise_density;
  const double drift = options_.accel_bias_rate_sigma_mps2;
  in.sigma_velocity_mps =
      IntegratedNoiseSigma(q, drift, dt_s, options_.accel_min_sigma_velocity_mps);
  in.sigma_position_m =
      std::max(options_.accel_min_sigma_position_m,
               std::hypot(q * std::pow(dt_s, 1.5) / std::sqrt(3.0), 0.5 * drift * dt_s * dt_s));
  problem_graph_->AddResidualBlock(InertialCost::Create(in), nullptr, a.pose.data(), a.tilt.data(),
                                   a.velocity.data(), b.pose.data(), b.tilt.data(),
                                   b.velocity.data(), global_.accel_bias.data(),
                                   global_.tilt_bias.data(), global_.motion.data());
}

void CalibrationGraph::AddPriors() {
  ceres::Problem& pb = *problem_graph_;
  if (options_.accelerometer_factor) {
    pb.AddResidualBlock(
        VectorPriorCost<3>::Create(Eigen::Vector3d::Zero(),
                                   Eigen::Vector3d::Constant(options_.accel_bias_sigma_mps2)),
        nullptr, global_.accel_bias.data());
  }
  AddGyroBiasPriors();
  AddRigAndGaugePriors();
}

// The gyro-bias priors (at rest, or the options' zero-mean ones; the yaw rate's goes on the
// motion block in AddRigAndGaugePriors). With the body tilt: a weak level prior on each
// keyframe (the tilt gauge, see CalibrationOptions), the height gauge at the first keyframe,
// and the roll- and pitch-rate bias prior.
void CalibrationGraph::AddGyroBiasPriors() {
  ceres::Problem& pb = *problem_graph_;
  Eigen::Vector3d bias_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_sigma(options_.tilt_bias_sigma_radps, options_.tilt_bias_sigma_radps,
                             options_.gyro_bias_sigma_radps);
  if (options_.rest_bias_prior) {
    const auto rest = EstimateRestGyroBias(problem_.motion, options_.rest_max_speed_mps,
                                           options_.rest_min_samples, options_.rest_margin_s);
    if (rest.has_value()) {
      bias_mean = rest->rate_radps;
      bias_sigma = rest->sigma_radps.cwiseMax(options_.rest_bias_min_sigma_radps);
      result_.rest_samples = rest->samples;
    }
  }
  gyro_bias_prior_sigma_ = bias_sigma;
  gyro_bias_prior_mean_ = bias_mean;
  if (!options_.estimate_body_tilt) return;
  const double level_sigma = options_.accelerometer_factor ? options_.inertial_tilt_prior_sigma_rad
                                                           : options_.tilt_prior_sigma_rad;
  for (int k = 0; k < num_kf_; ++k) {
    // Only the first keyframe's height is held (1e-4 m); the others are left to the data.
    const double sigma_z = k == 0 ? 1e-4 : 1e6;
    pb.AddResidualBlock(
        VectorPriorCost<3>::Create(Eigen::Vector3d::Zero(),
                                   Eigen::Vector3d(sigma_z, level_sigma, level_sigma)),
        nullptr, keyframes_[k].tilt.data());
  }
  pb.AddResidualBlock(VectorPriorCost<2>::Create(bias_mean.head<2>(), bias_sigma.head<2>()),
                      nullptr, global_.tilt_bias.data());
}

// The rig file's sigmas (and, without translation, its position held to 1e-6 m), the offset's
// prior, the motion block's, the gauge (the first keyframe at its dead-reckoned pose), the
// ground planes.
void CalibrationGraph::AddRigAndGaugePriors() {
  ceres::Problem& pb = *problem_graph_;
  const Rig& rig0 = problem_.initial_rig;
  const Eigen::Quaterniond q0(robot_from_cam_prior_.rotation());
  const Eigen::Vector3d p0 = robot_from_cam_prior_.translation();
  pb.AddResidualBlock(
      RigPriorCost::Create(q0, p0, rig0.sigmas.rotation_rad, rig0.sigmas.translation_m), nullptr,
      global_.rig.data());
  if (!options_.estimate_translation) {
    pb.AddResidualBlock(RigPriorCost::Create(q0, p0, 1e9, 1e-6), nullptr, global_.rig.data());
  }
  pb.AddResidualBlock(
      VectorPriorCost<1>::Create(Eigen::Matrix<double, 1, 1>(offset_prior_),
                                 Eigen::Matrix<double, 1, 1>(rig0.sigmas.time_offset_s)),
      nullptr, &global_.offset);
  pb.AddResidualBlock(VectorPriorCost<2>::Create(
                          Eigen::Vector2d(1.0, gyro_bias_prior_mean_.z()),
                          Eigen::Vector2d(options_.speed_scale_sigma, gyro_bias_prior_sigma_.z())),
                      nullptr, global_.motion.data());
  const std::array<double, 3>& pose0 = keyframes_[0].pose;
  pb.AddResidualBlock(
      VectorPriorCost<3>::Create(Eigen::Vector3d(pose0[kPoseX], pose0[kPoseY], pose0[kPoseTheta]),
                                 Eigen::Vector3d(1e-4, 1e-4, 1e-5)),
      nullptr, keyframes_[0].pose.data());
  if (options_.use_ground_plane) {
    for (const GroundPlaneMeasurement& g : problem_.ground_planes) {
      pb.AddResidualBlock(
          GroundPlaneCost::Create(g.normal_cam, g.distance_m, rig0.path_height_m,
                                  options_.ground_normal_sigma, options_.ground_distance_sigma_m),
          nullptr, global_.rig.data());
    }
  }
}

}  // namespace roughlabel::calibration::internal
