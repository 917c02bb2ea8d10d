#include "roughlabel/calibration/calibrator.h"

#include <ceres/covariance.h>
#include <ceres/manifold.h>
#include <ceres/product_manifold.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>

#include "roughlabel/calibration/cost_functions.h"
#include "roughlabel/calibration/inertial_cost.h"
#include "roughlabel/calibration/preintegration.h"
#include "roughlabel/calibration/sensor_noise.h"

namespace roughlabel::calibration {

ceres::Manifold* NewRigManifold() {
  return new ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>();
}

std::array<double, 6> RigSigmasFromTangentCovariance(const double* covariance_6x6) {
  std::array<double, 6> sigma{};
  for (int i = 0; i < 6; ++i) {
    sigma[i] = (i < 3 ? 2.0 : 1.0) * std::sqrt(std::max(0.0, covariance_6x6[i * 6 + i]));
  }
  return sigma;
}

namespace {

struct VisualResidual {
  ceres::ResidualBlockId id = nullptr;
  ceres::CostFunction* cost = nullptr;  // owned by the problem
  std::vector<double*> params;
  bool is_depth = false;
  double sigma = 1.0;  // to turn the whitened residual back into px or m
  int track = 0;
};

// Un-whitened error (px or m) of one residual block at the current parameters.
double BlockError(const VisualResidual& r) {
  double res[2] = {0, 0};
  if (!r.cost->Evaluate(r.params.data(), res, nullptr)) return 1e9;
  const double e2 = r.is_depth ? res[0] * res[0] : res[0] * res[0] + res[1] * res[1];
  return std::sqrt(e2) * r.sigma;
}

void RmsErrors(const std::vector<VisualResidual>& blocks, double* rms_px, double* rms_m) {
  double sp = 0, sm = 0;
  int np = 0, nm = 0;
  for (const VisualResidual& r : blocks) {
    if (r.id == nullptr) continue;
    const double e = BlockError(r);
    if (r.is_depth) {
      sm += e * e;
      ++nm;
    } else {
      sp += e * e;
      ++np;
    }
  }
  *rms_px = np > 0 ? std::sqrt(sp / np) : 0.0;
  *rms_m = nm > 0 ? std::sqrt(sm / nm) : 0.0;
}

ceres::LossFunction* MakeLoss(const CalibrationOptions& o) {
  switch (o.loss) {
    case RobustLoss::kHuber:
      return new ceres::HuberLoss(o.loss_scale);
    case RobustLoss::kCauchy:
      return new ceres::CauchyLoss(o.loss_scale);
    case RobustLoss::kNone:
      break;
  }
  return nullptr;
}

double Seconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

// The pose at time t carried from `from` along the dead-reckoned increments with the speed
// scale and the yaw-rate bias applied (a bias b turns the increment by -b dt, the chord by
// half of it), as DeadReckoningCost models them.
PathSample CarryPose(const DeadReckoningTable& dr, const PathSample& from, double t,
                     double speed_scale, double gyro_bias_radps) {
  const PathSample a = dr.PoseAt(from.t_s), b = dr.PoseAt(t);
  double dx, dy, dth;
  RelativePose(a.x_m, a.y_m, a.theta_rad, b.x_m, b.y_m, b.theta_rad, &dx, &dy, &dth);
  const double db = gyro_bias_radps * (t - from.t_s);
  const double c = std::cos(-0.5 * db), s = std::sin(-0.5 * db);
  PathSample p;
  p.t_s = t;
  ComposePose(from.x_m, from.y_m, from.theta_rad, speed_scale * (c * dx - s * dy),
              speed_scale * (s * dx + c * dy), dth - db, &p.x_m, &p.y_m, &p.theta_rad);
  return p;
}

// Initial values for a second pass (Calibrate's re-anchoring): the first pass's estimates,
// carried to the keyframe variables' new times.
struct WarmStart {
  Eigen::Isometry3d robot_from_cam = Eigen::Isometry3d::Identity();
  std::vector<std::array<double, 3>> poses, tilts, velocities;
  std::array<double, 2> motion = {1.0, 0.0}, tilt_bias = {0.0, 0.0};
  std::array<double, 3> accel_bias = {0.0, 0.0, 0.0};
  // Per track (CalibrationProblem::tracks), the solved landmark; NaN where there was none.
  std::vector<std::array<double, 3>> landmarks;
};

// One solve. `warm`: initial values instead of dead reckoning and depth; `solved_landmarks`:
// if not null, receives the landmarks per track (NaN where none); the covariance is skipped
// when the offset moved by more than `skip_covariance_beyond_s` (> 0), a re-anchored pass
// then replacing this one.
StatusOr<CalibrationResult> CalibrateOnce(const CalibrationProblem& problem,
                                          const CalibrationOptions& options, const WarmStart* warm,
                                          std::vector<std::array<double, 3>>* solved_landmarks,
                                          double skip_covariance_beyond_s) {
  const int num_kf = static_cast<int>(problem.keyframe_stamps_s.size());
  if (num_kf < 3) {
    return Status::Error("calibration needs at least 3 keyframes, got " + std::to_string(num_kf) +
                         ": record a longer session or lower the keyframe spacing");
  }
  if (problem.motion.size() < 2) {
    return Status::Error("calibration needs IMU and odometry samples; none were given");
  }
  for (int k = 1; k < num_kf; ++k) {
    if (!(problem.keyframe_stamps_s[k] > problem.keyframe_stamps_s[k - 1])) {
      return Status::Error("keyframe stamps must increase: keyframe " + std::to_string(k) +
                           " is not after keyframe " + std::to_string(k - 1) +
                           " (duplicate or out-of-order image stamps?)");
    }
  }
  if (options.accelerometer_factor && !options.estimate_body_tilt) {
    return Status::Error(
        "the accelerometer factor needs the body-tilt model (--calib_body_tilt): the "
        "accelerometer measures gravity in the tilted body frame");
  }
  if (options.accelerometer_factor) {
    // The accelerometer measures gravity: a mean specific force far from g is no data (an
    // IMU message without linear_acceleration) or the wrong unit.
    double sum = 0.0;
    for (const MotionSample& m : problem.motion) sum += m.specific_force_mps2.norm();
    const double mean = sum / problem.motion.size();
    if (!(std::abs(mean - options.gravity_mps2) < 0.2 * options.gravity_mps2)) {
      return Status::Error("the accelerometer's mean specific force is " + std::to_string(mean) +
                           " m/s^2, not gravity (" + std::to_string(options.gravity_mps2) +
                           "): the IMU messages carry no linear_acceleration or use another "
                           "unit; calibrate with --calib_accelerometer=false");
    }
  }
  if (!(problem.camera.fx > 0 && problem.camera.fy > 0)) {
    return Status::Error("calibration needs camera intrinsics (fx, fy > 0)");
  }
  const Rig& rig0 = problem.initial_rig;
  const DeadReckoningTable dr(problem.motion);
  const double offset0 = rig0.time_offset_s;
  const double offset_prior =
      std::isnan(problem.prior_time_offset_s) ? offset0 : problem.prior_time_offset_s;

  // --- Variables, initialised from dead reckoning and the initial rig. ---
  std::vector<double> kf_time(num_kf);
  std::vector<std::array<double, 3>> poses(num_kf);
  for (int k = 0; k < num_kf; ++k) {
    kf_time[k] = problem.keyframe_stamps_s[k] + offset0;
    const PathSample p = dr.PoseAt(kf_time[k]);
    poses[k] = {p.x_m, p.y_m, p.theta_rad};
  }
  // The rig prior's mean (the rig file's) and the initial value (the same, or a first pass's).
  const Eigen::Isometry3d robot_from_cam0 = rig0.cam_from_robot.inverse();
  const Eigen::Quaterniond q0(robot_from_cam0.rotation());
  const Eigen::Isometry3d robot_from_cam_init = warm ? warm->robot_from_cam : robot_from_cam0;
  const Eigen::Quaterniond q_init(robot_from_cam_init.rotation());
  std::array<double, 7> rig = {q_init.x(),
                               q_init.y(),
                               q_init.z(),
                               q_init.w(),
                               robot_from_cam_init.translation().x(),
                               robot_from_cam_init.translation().y(),
                               robot_from_cam_init.translation().z()};
  double offset = offset0;
  std::array<double, 2> motion = {1.0, 0.0};
  std::vector<std::array<double, 3>> tilts(num_kf, {0.0, 0.0, 0.0});  // z, roll, pitch
  std::array<double, 2> tilt_bias = {0.0, 0.0};
  // IMU velocities (accelerometer factor), initialised along the dead-reckoned heading.
  std::vector<std::array<double, 3>> velocities(num_kf);
  for (int k = 0; k < num_kf; ++k) {
    const double v = dr.MotionAt(kf_time[k]).speed_mps;
    velocities[k] = {v * std::cos(poses[k][2]), v * std::sin(poses[k][2]), 0.0};
  }
  std::array<double, 3> accel_bias = {0.0, 0.0, 0.0};
  if (warm != nullptr) {
    CHECK_EQ(warm->poses.size(), poses.size());
    poses = warm->poses;
    tilts = warm->tilts;
    if (!warm->velocities.empty()) velocities = warm->velocities;
    motion = warm->motion;
    tilt_bias = warm->tilt_bias;
    accel_bias = warm->accel_bias;
  }

  const PinholeCamera& cam = problem.camera;
  std::vector<std::array<double, 3>> landmarks;
  std::vector<int> landmark_track;
  landmarks.reserve(problem.tracks.size());
  for (size_t t = 0; t < problem.tracks.size(); ++t) {
    const Track& track = problem.tracks[t];
    if (track.observations.size() < 2) continue;
    const TrackObservation* first = nullptr;
    for (const TrackObservation& o : track.observations) {
      if (std::isfinite(o.depth_m) && o.depth_m > 0) {
        first = &o;
        break;
      }
    }
    if (first == nullptr) continue;  // no depth anywhere: cannot be initialised
    if (first->keyframe < 0 || first->keyframe >= num_kf) {
      return Status::Error("track " + std::to_string(t) + " refers to keyframe " +
                           std::to_string(first->keyframe) + " of " + std::to_string(num_kf));
    }
    const double z = first->depth_m;
    const Eigen::Vector3d pc((first->pixel.x() - cam.cx - cam.tx) / cam.fx * z,
                             (first->pixel.y() - cam.cy - cam.ty) / cam.fy * z, z);
    const Eigen::Vector3d pr = robot_from_cam_init * pc;
    const auto& pose = poses[first->keyframe];
    const auto& tilt = tilts[first->keyframe];
    const Eigen::Vector3d pw =
        BodyAttitude(pose.data(), tilt.data()) * pr + Eigen::Vector3d(pose[0], pose[1], tilt[0]);
    landmarks.push_back({pw.x(), pw.y(), pw.z()});
    if (warm != nullptr && t < warm->landmarks.size() && std::isfinite(warm->landmarks[t][0])) {
      landmarks.back() = warm->landmarks[t];
    }
    landmark_track.push_back(static_cast<int>(t));
  }
  if (landmarks.empty()) {
    return Status::Error(
        "no feature track with depth was seen in two keyframes: the images have no trackable "
        "texture, the depth topic is empty, or the keyframes are too far apart");
  }

  // --- The problem. ---
  ceres::Problem::Options problem_options;
  ceres::Problem pb(problem_options);
  pb.AddParameterBlock(rig.data(), 7, NewRigManifold());
  pb.AddParameterBlock(&offset, 1);
  pb.SetParameterLowerBound(&offset, 0, offset_prior - options.max_time_offset_s);
  pb.SetParameterUpperBound(&offset, 0, offset_prior + options.max_time_offset_s);
  pb.AddParameterBlock(motion.data(), 2);
  if (!options.estimate_speed_scale && !options.estimate_gyro_bias) {
    pb.SetParameterBlockConstant(motion.data());
  } else if (!options.estimate_speed_scale || !options.estimate_gyro_bias) {
    pb.SetManifold(motion.data(),
                   new ceres::SubsetManifold(2, {options.estimate_speed_scale ? 1 : 0}));
  }
  for (auto& p : poses) pb.AddParameterBlock(p.data(), 3);
  for (auto& z : tilts) {
    pb.AddParameterBlock(z.data(), 3);
    if (!options.estimate_body_tilt) pb.SetParameterBlockConstant(z.data());
  }
  pb.AddParameterBlock(tilt_bias.data(), 2);
  if (!options.estimate_body_tilt) pb.SetParameterBlockConstant(tilt_bias.data());

  CalibrationResult result;
  std::vector<VisualResidual> visual;
  int num_obs = 0;
  std::vector<bool> landmark_used(landmarks.size(), false);
  for (size_t l = 0; l < landmarks.size(); ++l) {
    const Track& track = problem.tracks[landmark_track[l]];
    // Observations that survive the initial-depth check (one the initial guess puts behind or
    // right in front of the camera would stop the solver); a landmark needs two of them.
    std::vector<const TrackObservation*> usable;
    for (const TrackObservation& o : track.observations) {
      if (o.keyframe < 0 || o.keyframe >= num_kf) {
        return Status::Error("track " + std::to_string(landmark_track[l]) + " refers to keyframe " +
                             std::to_string(o.keyframe) + " of " + std::to_string(num_kf));
      }
      FrameTiming timing{&dr, problem.keyframe_stamps_s[o.keyframe], kf_time[o.keyframe]};
      if (LandmarkInCamera<double>(timing, poses[o.keyframe].data(), rig.data(), &offset,
                                   landmarks[l].data(), motion.data(), tilts[o.keyframe].data())
              .z() < options.min_initial_depth_m) {
        ++result.num_observations_skipped;
        continue;
      }
      usable.push_back(&o);
    }
    if (usable.size() < 2) continue;
    landmark_used[l] = true;
    for (const TrackObservation* op : usable) {
      const TrackObservation& o = *op;
      FrameTiming timing{&dr, problem.keyframe_stamps_s[o.keyframe], kf_time[o.keyframe]};
      std::vector<double*> params = {
          poses[o.keyframe].data(), rig.data(),    &offset,
          landmarks[l].data(),      motion.data(), tilts[o.keyframe].data()};
      VisualResidual r;
      r.cost = ReprojectionCost::Create(timing, cam, o.pixel, options.pixel_sigma_px);
      r.params = params;
      r.sigma = options.pixel_sigma_px;
      r.track = static_cast<int>(l);
      r.id = pb.AddResidualBlock(r.cost, MakeLoss(options), params);
      visual.push_back(r);
      ++num_obs;
      if (options.use_depth_factors && std::isfinite(o.depth_m) && o.depth_m > 0) {
        VisualResidual d;
        d.sigma = DepthSigma(o.depth_m, options.depth_sigma0_m, options.depth_sigma_per_m2);
        d.cost = DepthCost::Create(timing, o.depth_m, d.sigma);
        d.params = params;
        d.is_depth = true;
        d.track = static_cast<int>(l);
        d.id = pb.AddResidualBlock(d.cost, MakeLoss(options), params);
        visual.push_back(d);
      }
    }
  }
  if (std::find(landmark_used.begin(), landmark_used.end(), true) == landmark_used.end()) {
    return Status::Error(
        "no landmark is in front of the camera in two keyframes at the initial guess: check "
        "the rig's cam_from_robot (is the camera looking forward?)");
  }
  // Dead-reckoning and body-tilt factors between consecutive keyframes, from one increment.
  const Eigen::Vector3d imu_position_robot = rig0.imu_from_robot.inverse().translation();
  for (int k = 0; k + 1 < num_kf; ++k) {
    const PathSample a = dr.PoseAt(kf_time[k]);
    const PathSample b = dr.PoseAt(kf_time[k + 1]);
    DeadReckoningIncrement inc;
    RelativePose(a.x_m, a.y_m, a.theta_rad, b.x_m, b.y_m, b.theta_rad, &inc.dx_m, &inc.dy_m,
                 &inc.dtheta_rad);
    inc.dt_s = kf_time[k + 1] - kf_time[k];
    const double dist = std::hypot(inc.dx_m, inc.dy_m);
    inc.sigma_theta_rad =
        std::max(options.dr_min_sigma_rad, options.dr_yaw_rate_sigma_radps * inc.dt_s);
    inc.sigma_along_m = IntegratedNoiseSigma(
        problem.speed_noise_density, options.dr_speed_sigma_mps, inc.dt_s, options.dr_min_sigma_m);
    inc.sigma_across_m = std::max(options.dr_min_sigma_m, 0.5 * dist * inc.sigma_theta_rad);
    const bool gyro_rotation = options.estimate_body_tilt && options.gyro_rotation_factor;
    inc.use_heading = !gyro_rotation;
    pb.AddResidualBlock(DeadReckoningCost::Create(inc), nullptr, poses[k].data(),
                        poses[k + 1].data(), motion.data());
    if (!options.estimate_body_tilt) continue;
    if (gyro_rotation) {
      GyroRotationIncrement rot;
      rot.a_from_b = dr.GyroRotation(kf_time[k], kf_time[k + 1]);
      rot.dt_s = inc.dt_s;
      rot.sigma_rad =
          IntegratedNoiseSigma(problem.gyro_noise_density, options.gyro_rate_sigma_radps, inc.dt_s,
                               options.gyro_min_sigma_rad);
      pb.AddResidualBlock(GyroRotationCost::Create(rot), nullptr, poses[k].data(),
                          poses[k + 1].data(), tilts[k].data(), tilts[k + 1].data(),
                          tilt_bias.data(), motion.data());
    }
    TiltIncrement tilt;
    tilt.use_tilt = !gyro_rotation;
    tilt.gyro_integral_rad = dr.GyroIntegral(kf_time[k], kf_time[k + 1]);
    tilt.dx_m = inc.dx_m;
    tilt.dt_s = inc.dt_s;
    tilt.sigma_tilt_rad =
        std::max(options.tilt_min_sigma_rad, options.tilt_rate_sigma_radps * inc.dt_s);
    tilt.sigma_height_m = options.height_sigma_m + options.height_sigma_per_m * std::abs(inc.dx_m);
    tilt.use_height = !options.accelerometer_factor;
    if (tilt.use_tilt || tilt.use_height) {
      pb.AddResidualBlock(TiltIncrementCost::Create(tilt), nullptr, tilts[k].data(),
                          tilts[k + 1].data(), tilt_bias.data());
    }
    if (options.accelerometer_factor) {
      InertialIncrement in;
      in.preintegration = PreintegrateImu(dr, kf_time[k], kf_time[k + 1]);
      in.imu_position_robot = imu_position_robot;
      in.gravity_mps2 = options.gravity_mps2;
      const double dt = inc.dt_s, q = options.accel_noise_density;
      const double drift = options.accel_bias_rate_sigma_mps2;
      in.sigma_velocity_mps =
          IntegratedNoiseSigma(q, drift, dt, options.accel_min_sigma_velocity_mps);
      in.sigma_position_m =
          std::max(options.accel_min_sigma_position_m,
                   std::hypot(q * std::pow(dt, 1.5) / std::sqrt(3.0), 0.5 * drift * dt * dt));
      pb.AddResidualBlock(InertialCost::Create(in), nullptr, poses[k].data(), tilts[k].data(),
                          velocities[k].data(), poses[k + 1].data(), tilts[k + 1].data(),
                          velocities[k + 1].data(), accel_bias.data(), tilt_bias.data(),
                          motion.data());
    }
  }
  if (options.accelerometer_factor) {
    pb.AddResidualBlock(
        VectorPriorCost<3>::Create(Eigen::Vector3d::Zero(),
                                   Eigen::Vector3d::Constant(options.accel_bias_sigma_mps2)),
        nullptr, accel_bias.data());
  }
  // Gyro-bias priors: at rest, or the options' zero-mean ones.
  Eigen::Vector3d bias_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_sigma(options.tilt_bias_sigma_radps, options.tilt_bias_sigma_radps,
                             options.gyro_bias_sigma_radps);
  if (options.rest_bias_prior) {
    const auto rest = EstimateRestGyroBias(problem.motion, options.rest_max_speed_mps,
                                           options.rest_min_samples, options.rest_margin_s);
    if (rest.has_value()) {
      bias_mean = rest->rate_radps;
      bias_sigma = rest->sigma_radps.cwiseMax(options.rest_bias_min_sigma_radps);
      result.rest_samples = rest->samples;
    }
  }
  // Body tilt: a weak level prior on each keyframe (the tilt gauge, see CalibrationOptions),
  // the height gauge at the first keyframe.
  if (options.estimate_body_tilt) {
    const double level_sigma = options.accelerometer_factor ? options.inertial_tilt_prior_sigma_rad
                                                            : options.tilt_prior_sigma_rad;
    for (int k = 0; k < num_kf; ++k) {
      // Only the first keyframe's height is held (1e-4 m); the others are left to the data.
      const double sigma_z = k == 0 ? 1e-4 : 1e6;
      pb.AddResidualBlock(
          VectorPriorCost<3>::Create(Eigen::Vector3d::Zero(),
                                     Eigen::Vector3d(sigma_z, level_sigma, level_sigma)),
          nullptr, tilts[k].data());
    }
    pb.AddResidualBlock(VectorPriorCost<2>::Create(bias_mean.head<2>(), bias_sigma.head<2>()),
                        nullptr, tilt_bias.data());
  }
  // Priors: the rig file's sigmas; the gauge (first keyframe at its dead-reckoned pose).
  pb.AddResidualBlock(RigPriorCost::Create(q0, robot_from_cam0.translation(),
                                           rig0.sigmas.rotation_rad, rig0.sigmas.translation_m),
                      nullptr, rig.data());
  if (!options.estimate_translation) {
    pb.AddResidualBlock(RigPriorCost::Create(q0, robot_from_cam0.translation(), 1e9, 1e-6), nullptr,
                        rig.data());
  }
  pb.AddResidualBlock(
      VectorPriorCost<1>::Create(Eigen::Matrix<double, 1, 1>(offset_prior),
                                 Eigen::Matrix<double, 1, 1>(rig0.sigmas.time_offset_s)),
      nullptr, &offset);
  pb.AddResidualBlock(
      VectorPriorCost<2>::Create(Eigen::Vector2d(1.0, bias_mean.z()),
                                 Eigen::Vector2d(options.speed_scale_sigma, bias_sigma.z())),
      nullptr, motion.data());
  pb.AddResidualBlock(
      VectorPriorCost<3>::Create(Eigen::Vector3d(poses[0][0], poses[0][1], poses[0][2]),
                                 Eigen::Vector3d(1e-4, 1e-4, 1e-5)),
      nullptr, poses[0].data());
  if (options.use_ground_plane) {
    for (const GroundPlaneMeasurement& g : problem.ground_planes) {
      pb.AddResidualBlock(
          GroundPlaneCost::Create(g.normal_cam, g.distance_m, rig0.path_height_m,
                                  options.ground_normal_sigma, options.ground_distance_sigma_m),
          nullptr, rig.data());
    }
  }

  result.num_keyframes = num_kf;
  result.num_landmarks =
      static_cast<int>(std::count(landmark_used.begin(), landmark_used.end(), true));
  result.num_observations = num_obs;
  RmsErrors(visual, &result.initial_reprojection_rms_px, &result.initial_depth_rms_m);

  // --- Solve (landmarks first in the elimination order: Schur complement). ---
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_SCHUR;
  so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  so.max_num_iterations = options.max_iterations;
  so.num_threads = std::max(1, options.num_threads);
  so.function_tolerance = options.function_tolerance;
  so.gradient_tolerance = 1e-14;
  // Relative to the norm of all parameters (landmarks tens of metres away): keep it small so
  // that the calibration blocks themselves converge.
  so.parameter_tolerance = 1e-14;
  so.minimizer_progress_to_stdout = options.verbose;
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (size_t l = 0; l < landmarks.size(); ++l) {
    if (landmark_used[l]) ordering->AddElementToGroup(landmarks[l].data(), 0);
  }
  for (auto& p : poses) ordering->AddElementToGroup(p.data(), 1);
  for (auto& z : tilts) ordering->AddElementToGroup(z.data(), 1);
  ordering->AddElementToGroup(tilt_bias.data(), 1);
  if (options.accelerometer_factor) {
    for (auto& v : velocities) ordering->AddElementToGroup(v.data(), 1);
    ordering->AddElementToGroup(accel_bias.data(), 1);
  }
  ordering->AddElementToGroup(rig.data(), 1);
  ordering->AddElementToGroup(&offset, 1);
  ordering->AddElementToGroup(motion.data(), 1);
  so.linear_solver_ordering = ordering;

  const auto t_solve = std::chrono::steady_clock::now();
  ceres::Solver::Summary summary;
  ceres::Solve(so, &pb, &summary);
  result.iterations = static_cast<int>(summary.iterations.size());
  if (!summary.IsSolutionUsable()) {
    return Status::Error("the calibration solve failed (" + summary.message +
                         "): check the rig's initial extrinsics and the session's data");
  }
  if (options.outlier_threshold_px > 0) {
    int removed = 0;
    for (VisualResidual& r : visual) {
      if (r.is_depth || r.id == nullptr) continue;
      if (BlockError(r) > options.outlier_threshold_px) {
        pb.RemoveResidualBlock(r.id);
        r.id = nullptr;
        ++removed;
      }
    }
    // A depth factor goes with its reprojection factor.
    for (size_t i = 0; i + 1 < visual.size(); ++i) {
      if (!visual[i].is_depth && visual[i].id == nullptr && visual[i + 1].is_depth &&
          visual[i + 1].id != nullptr && visual[i + 1].params[0] == visual[i].params[0] &&
          visual[i + 1].params[3] == visual[i].params[3]) {
        pb.RemoveResidualBlock(visual[i + 1].id);
        visual[i + 1].id = nullptr;
      }
    }
    result.num_outliers_removed = removed;
    if (removed > 0) {
      // A landmark left with fewer than two reprojection factors is not determined (rank
      // deficiency): remove it with its remaining factors.
      std::vector<int> reprojections(landmarks.size(), 0);
      for (const VisualResidual& r : visual) {
        if (!r.is_depth && r.id != nullptr) ++reprojections[r.track];
      }
      for (VisualResidual& r : visual) {
        if (r.id != nullptr && reprojections[r.track] < 2) {
          pb.RemoveResidualBlock(r.id);
          r.id = nullptr;
        }
      }
      for (size_t l = 0; l < landmarks.size(); ++l) {
        if (landmark_used[l] && reprojections[l] < 2) {
          ordering->Remove(landmarks[l].data());
          pb.RemoveParameterBlock(landmarks[l].data());
          landmark_used[l] = false;
        }
      }
      ceres::Solver::Summary second;
      ceres::Solve(so, &pb, &second);
      result.iterations += static_cast<int>(second.iterations.size());
      summary = second;
    }
  }
  result.solve_time_s = Seconds(t_solve);
  result.termination = ceres::TerminationTypeToString(summary.termination_type) +
                       std::string(": ") + summary.message;
  result.brief_report = summary.BriefReport();
  if (summary.termination_type == ceres::FAILURE || !summary.IsSolutionUsable()) {
    return Status::Error("the calibration solve failed (" + result.termination +
                         "): check the rig's initial extrinsics and the session's data");
  }
  RmsErrors(visual, &result.final_reprojection_rms_px, &result.final_depth_rms_m);
  result.num_landmarks =
      static_cast<int>(std::count(landmark_used.begin(), landmark_used.end(), true));

  // --- Results. ---
  const Eigen::Quaterniond q(rig[3], rig[0], rig[1], rig[2]);
  Eigen::Isometry3d robot_from_cam = Eigen::Isometry3d::Identity();
  robot_from_cam.linear() = q.normalized().toRotationMatrix();
  robot_from_cam.translation() = Eigen::Vector3d(rig[4], rig[5], rig[6]);
  result.cam_from_robot = robot_from_cam.inverse();
  result.time_offset_s = offset;
  result.speed_scale = motion[0];
  result.gyro_bias_radps = motion[1];
  for (int k = 0; k < num_kf; ++k) {
    result.keyframe_poses.push_back({kf_time[k], poses[k][0], poses[k][1], poses[k][2]});
    result.keyframe_tilts.emplace_back(tilts[k][0], tilts[k][1], tilts[k][2]);
  }
  result.tilt_bias_radps = Eigen::Vector2d(tilt_bias[0], tilt_bias[1]);
  if (options.accelerometer_factor) {
    result.accel_bias_mps2 = Eigen::Vector3d(accel_bias[0], accel_bias[1], accel_bias[2]);
    for (const auto& v : velocities) result.keyframe_velocities_mps.emplace_back(v[0], v[1], v[2]);
  }

  // --- Uncertainty and observability. ---
  const Eigen::AngleAxisd change(q.normalized() * q0.conjugate());
  const Eigen::Vector3d rot_change = change.angle() * change.axis();
  const char* rot_names[3] = {"rotation_roll_rad", "rotation_pitch_rad", "rotation_yaw_rad"};
  const char* pos_names[3] = {"camera_x_m", "camera_y_m", "camera_z_m"};
  for (int i = 0; i < 3; ++i) {
    result.parameters.push_back({rot_names[i], rot_change[i], rig0.sigmas.rotation_rad});
  }
  for (int i = 0; i < 3; ++i) {
    result.parameters.push_back({pos_names[i], rig[4 + i], rig0.sigmas.translation_m});
  }
  result.parameters.push_back({"time_offset_s", offset, rig0.sigmas.time_offset_s});
  if (options.estimate_speed_scale) {
    result.parameters.push_back({"speed_scale", motion[0], options.speed_scale_sigma});
  }
  if (options.estimate_gyro_bias) {
    result.parameters.push_back({"gyro_bias_radps", motion[1], bias_sigma.z()});
  }
  const bool replaced =
      skip_covariance_beyond_s > 0.0 && std::abs(offset - offset0) > skip_covariance_beyond_s;
  if (options.compute_covariance && replaced) {
    result.covariance_message = "skipped: the offset moved, a re-anchored pass follows";
  } else if (options.compute_covariance) {
    const auto t_cov = std::chrono::steady_clock::now();
    std::vector<std::pair<const double*, const double*>> blocks = {{rig.data(), rig.data()},
                                                                   {&offset, &offset}};
    const bool motion_free = options.estimate_speed_scale || options.estimate_gyro_bias;
    if (motion_free) blocks.push_back({motion.data(), motion.data()});
    // Sparse QR first (fast on the full problem); when it reports rank deficiency, dense SVD
    // with the small singular values dropped (survives rank deficiency) if the problem is
    // small enough for a dense decomposition.
    ceres::Covariance::Options co;
    co.num_threads = so.num_threads;
    co.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    co.algorithm_type = ceres::SPARSE_QR;
    auto covariance = std::make_unique<ceres::Covariance>(co);
    bool ok = covariance->Compute(blocks, &pb);
    std::string method = "SPARSE_QR";
    if (!ok && pb.NumParameters() <= 3000) {
      co.algorithm_type = ceres::DENSE_SVD;
      co.null_space_rank = -1;
      co.min_reciprocal_condition_number = 1e-14;
      covariance = std::make_unique<ceres::Covariance>(co);
      ok = covariance->Compute(blocks, &pb);
      method = "DENSE_SVD";
    }
    result.covariance_time_s = Seconds(t_cov);
    result.covariance_ok = ok;
    if (!ok) {
      result.covariance_message =
          "ceres::Covariance failed (rank-deficient and too large for dense SVD): standard "
          "deviations are unknown";
    } else {
      result.covariance_message = "ceres::Covariance " + method;
      // Heap buffers sized for the ambient dimension (7x7), of which the tangent (6x6) is used.
      std::vector<double> c_rig(49, 0.0), c_off(4, 0.0), c_m(9, 0.0);
      covariance->GetCovarianceBlockInTangentSpace(rig.data(), rig.data(), c_rig.data());
      covariance->GetCovarianceBlock(&offset, &offset, c_off.data());
      std::vector<double> sig;
      for (double v : RigSigmasFromTangentCovariance(c_rig.data())) sig.push_back(v);
      sig.push_back(std::sqrt(std::max(0.0, c_off[0])));
      if (motion_free) {
        covariance->GetCovarianceBlock(motion.data(), motion.data(), c_m.data());
        if (options.estimate_speed_scale) sig.push_back(std::sqrt(std::max(0.0, c_m[0])));
        if (options.estimate_gyro_bias) sig.push_back(std::sqrt(std::max(0.0, c_m[3])));
      }
      for (size_t i = 0; i < result.parameters.size() && i < sig.size(); ++i) {
        ParameterEstimate& p = result.parameters[i];
        p.posterior_sigma = sig[i];
        p.data_determined = sig[i] < options.data_determined_ratio * p.prior_sigma;
        if (!options.estimate_translation && i >= 3 && i < 6) {
          p.posterior_sigma = p.prior_sigma;  // held at the rig file's value
          p.data_determined = false;
        }
      }
    }
  }
  if (solved_landmarks != nullptr) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    solved_landmarks->assign(problem.tracks.size(), {nan, nan, nan});
    for (size_t l = 0; l < landmarks.size(); ++l) {
      if (landmark_used[l]) (*solved_landmarks)[landmark_track[l]] = landmarks[l];
    }
  }
  return result;
}

// The first pass's estimates carried to the keyframe variables' new times, stamp + the solved
// offset: poses by the dead reckoning (CarryPose), roll and pitch by the gyro to first order,
// velocities and heights by the accelerometer, landmarks kept.
WarmStart CarryToSolvedOffset(const CalibrationProblem& problem, const CalibrationOptions& options,
                              const CalibrationResult& r,
                              std::vector<std::array<double, 3>> landmarks) {
  const DeadReckoningTable dr(problem.motion);
  WarmStart warm;
  warm.robot_from_cam = r.cam_from_robot.inverse();
  warm.motion = {r.speed_scale, r.gyro_bias_radps};
  warm.tilt_bias = {r.tilt_bias_radps.x(), r.tilt_bias_radps.y()};
  warm.accel_bias = {r.accel_bias_mps2.x(), r.accel_bias_mps2.y(), r.accel_bias_mps2.z()};
  const Eigen::Vector3d lever = problem.initial_rig.imu_from_robot.inverse().translation();
  const Eigen::Vector3d g(0.0, 0.0, -options.gravity_mps2);
  for (size_t k = 0; k < r.keyframe_poses.size(); ++k) {
    const PathSample& p = r.keyframe_poses[k];
    const double t1 = problem.keyframe_stamps_s[k] + r.time_offset_s;
    const PathSample carried = CarryPose(dr, p, t1, r.speed_scale, r.gyro_bias_radps);
    const std::array<double, 3> pose = {carried.x_m, carried.y_m, carried.theta_rad};
    warm.poses.push_back(pose);
    double dx, dy, dth;  // the carried increment in the keyframe's frame (dx: forward)
    RelativePose(p.x_m, p.y_m, p.theta_rad, carried.x_m, carried.y_m, carried.theta_rad, &dx, &dy,
                 &dth);
    const Eigen::Vector3d& tilt = r.keyframe_tilts[k];
    const Eigen::Vector3d w =
        dr.GyroIntegral(std::min(p.t_s, t1), std::max(p.t_s, t1)) * (t1 >= p.t_s ? 1.0 : -1.0);
    const double roll1 = tilt.y() + w.x() + tilt.z() * w.z();
    const double pitch1 = tilt.z() + w.y() - tilt.y() * w.z();
    double z = tilt.x() - tilt.z() * dx;
    if (!r.keyframe_velocities_mps.empty()) {
      // Velocity and height carried by the accelerometer, integrated from the earlier of the
      // two times (Forster's increments are in the body frame there).
      const double dt = t1 - p.t_s;
      const ImuPreintegration q = PreintegrateImu(
          dr, std::min(p.t_s, t1), std::max(p.t_s, t1),
          Eigen::Vector3d(r.tilt_bias_radps.x(), r.tilt_bias_radps.y(), r.gyro_bias_radps),
          r.accel_bias_mps2);
      const std::array<double, 3> pose0 = {p.x_m, p.y_m, p.theta_rad};
      const std::array<double, 3> tilt0 = {tilt.x(), tilt.y(), tilt.z()};
      const std::array<double, 3> tilt1 = {0.0, roll1, pitch1};
      const Eigen::Matrix3d r0 = BodyAttitude(pose0.data(), tilt0.data());
      const Eigen::Matrix3d r1 = BodyAttitude(pose.data(), tilt1.data());
      const Eigen::Vector3d& v0 = r.keyframe_velocities_mps[k];
      const double imu_z0 = tilt.x() + (r0 * lever).z();
      Eigen::Vector3d v1;
      double imu_z1;
      if (dt >= 0.0) {
        v1 = v0 + g * dt + r0 * q.delta_v;
        imu_z1 = imu_z0 + v0.z() * dt + 0.5 * g.z() * dt * dt + (r0 * q.delta_p).z();
      } else {  // v0 = v1 + g |dt| + R1 Δv, z0 = z1 + v1 |dt| + ½ g dt² + R1 Δp
        const double h = -dt;
        v1 = v0 - g * h - r1 * q.delta_v;
        imu_z1 = imu_z0 - v1.z() * h - 0.5 * g.z() * h * h - (r1 * q.delta_p).z();
      }
      z = imu_z1 - (r1 * lever).z();
      warm.velocities.push_back({v1.x(), v1.y(), v1.z()});
    }
    warm.tilts.push_back({z, roll1, pitch1});
  }
  warm.landmarks = std::move(landmarks);
  return warm;
}

}  // namespace

StatusOr<CalibrationResult> Calibrate(const CalibrationProblem& problem,
                                      const CalibrationOptions& options) {
  std::vector<std::array<double, 3>> landmarks;
  auto first = CalibrateOnce(problem, options, nullptr, &landmarks, options.reanchor_threshold_s);
  if (!first.ok()) return first;
  const double offset0 = problem.initial_rig.time_offset_s;
  const double shift = first->time_offset_s - offset0;
  if (!(options.reanchor_threshold_s > 0.0) || std::abs(shift) <= options.reanchor_threshold_s) {
    return first;
  }
  // Re-anchor: the keyframe variables move to stamp + the estimated offset, so that a frame's
  // pose is no longer carried over the coarse search's error by the within-interval model
  // (planar dead reckoning, first-order tilt, a climb along the pitch). The first pass's
  // estimates, carried to the new times, start the second; the priors stay.
  const CalibrationResult& r = *first;
  const WarmStart warm = CarryToSolvedOffset(problem, options, r, std::move(landmarks));
  CalibrationProblem second = problem;
  second.initial_rig.time_offset_s = first->time_offset_s;
  if (std::isnan(second.prior_time_offset_s)) second.prior_time_offset_s = offset0;
  auto out = CalibrateOnce(second, options, &warm, nullptr, 0.0);
  if (!out.ok()) {
    // Keep the first pass's answer rather than none, and say so.
    CalibrationResult kept = *first;
    kept.termination += " (the re-anchored second pass failed: " + out.status().message() + ")";
    return kept;
  }
  out->reanchored = true;
  out->first_pass_time_offset_s = first->time_offset_s;
  out->initial_reprojection_rms_px = r.initial_reprojection_rms_px;
  out->initial_depth_rms_m = r.initial_depth_rms_m;
  out->iterations += r.iterations;
  out->solve_time_s += r.solve_time_s;
  return out;
}

Path CorrectedTrajectory(const std::vector<MotionSample>& motion, const Path& keyframe_poses,
                         double speed_scale, double gyro_bias_radps) {
  Path out;
  if (motion.size() < 2 || keyframe_poses.empty()) return out;
  const DeadReckoningTable dr(motion);
  auto from_keyframe = [&](int k, double t) {
    return CarryPose(dr, keyframe_poses[k], t, speed_scale, gyro_bias_radps);
  };
  const int n = static_cast<int>(keyframe_poses.size());
  int k = 0;
  out.reserve(motion.size());
  for (const MotionSample& m : motion) {
    const double t = m.t_s;
    while (k + 1 < n && keyframe_poses[k + 1].t_s <= t) ++k;
    if (t < keyframe_poses.front().t_s) {
      out.push_back(from_keyframe(0, t));
    } else if (k + 1 >= n) {
      out.push_back(from_keyframe(n - 1, t));
    } else {
      const PathSample f = from_keyframe(k, t);
      const PathSample b = from_keyframe(k + 1, t);
      const double span = keyframe_poses[k + 1].t_s - keyframe_poses[k].t_s;
      const double a = span > 0 ? (t - keyframe_poses[k].t_s) / span : 0.0;
      out.push_back({t, (1 - a) * f.x_m + a * b.x_m, (1 - a) * f.y_m + a * b.y_m,
                     (1 - a) * f.theta_rad + a * b.theta_rad});
    }
  }
  return out;
}

}  // namespace roughlabel::calibration
