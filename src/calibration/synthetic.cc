#include "roughlabel/calibration/synthetic.h"

#include <cmath>

#include "roughlabel/core/options_check.h"
#include "roughlabel/core/random.h"

namespace roughlabel::calibration {
namespace {

constexpr double kGravity = 9.81;  // m/s², as CalibrationOptions::gravity_mps2

}  // namespace

Status SyntheticOptions::Check() const {
  ROUGHLABEL_RETURN_IF_ERROR(AllPositive({{"duration_s", duration_s},
                                          {"imu_rate_hz", imu_rate_hz},
                                          {"camera_rate_hz", camera_rate_hz},
                                          {"speed_scale", speed_scale}}));
  ROUGHLABEL_RETURN_IF_ERROR(
      AllNonNegative({{"pixel_noise_px", pixel_noise_px},
                      {"depth_noise_per_m2", depth_noise_per_m2},
                      {"rotation_error_rad", rotation_error_rad},
                      {"position_error_m", position_error_m},
                      {"body_tilt_amplitude_rad", body_tilt_amplitude_rad}}));
  ROUGHLABEL_CHECK_FIELD(num_landmarks >= 3, "num_landmarks", ">= 3", num_landmarks);
  return Status::Ok();
}

PinholeCamera SyntheticCamera() {
  PinholeCamera c;
  c.fx = c.fy = 600.0;
  c.cx = 511.5;
  c.cy = 271.5;
  c.width = 1024;
  c.height = 544;
  return c;
}

Eigen::Isometry3d SyntheticCamFromRobot() {
  Eigen::Isometry3d robot_from_cam = Eigen::Isometry3d::Identity();
  const Eigen::Matrix3d pitch =
      Eigen::AngleAxisd(10.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  robot_from_cam.linear() = pitch * RobotFromOpticalRotation();
  robot_from_cam.translation() = Eigen::Vector3d(1.5, 0.1, 0.3);
  return robot_from_cam.inverse();
}

SyntheticSession MakeSyntheticSession(const SyntheticOptions& o) {
  Rng rng(o.seed);
  SyntheticSession s;
  const PinholeCamera cam = SyntheticCamera();
  s.truth.cam_from_robot = SyntheticCamFromRobot();
  s.truth.time_offset_s = o.time_offset_s;
  s.truth.path_height_m = 2.0;
  s.truth.camera.fx = cam.fx;
  s.truth.camera.fy = cam.fy;
  s.truth.camera.cx = cam.cx;
  s.truth.camera.cy = cam.cy;

  // True motion: speed changes and turns both ways; seed shifts the phases.
  const double ph1 = rng.Uniform(0, 2 * M_PI), ph2 = rng.Uniform(0, 2 * M_PI);
  const int n_imu = static_cast<int>(o.duration_s * o.imu_rate_hz) + 1;
  const double ph3 = rng.Uniform(0, 2 * M_PI), ph4 = rng.Uniform(0, 2 * M_PI);
  const double wr = 2 * M_PI * 0.7, wp = 2 * M_PI * 1.1, a = o.body_tilt_amplitude_rad;
  auto tilt_at = [&](double t, double* roll, double* pitch, double* roll_rate, double* pitch_rate) {
    *roll = o.body_lean_roll_rad + a * std::sin(wr * t + ph3);
    *pitch = o.body_lean_pitch_rad + a * std::sin(wp * t + ph4);
    *roll_rate = a * wr * std::cos(wr * t + ph3);
    *pitch_rate = a * wp * std::cos(wp * t + ph4);
  };
  std::vector<MotionSample> truth_motion, measured;
  for (int i = 0; i < n_imu; ++i) {
    MotionSample m;
    m.t_s = 100.0 + i / o.imu_rate_hz;
    const double t = i / o.imu_rate_hz;
    m.speed_mps = 5.0 + 2.0 * std::sin(0.7 * t + ph1);
    m.yaw_rate_radps = 0.25 * std::sin(0.5 * t + ph2) + 0.12 * std::sin(1.3 * t);
    if (o.constant_motion) {
      m.speed_mps = 5.0;
      m.yaw_rate_radps = 0.1;
    }
    truth_motion.push_back(m);
    MotionSample meas = m;
    meas.speed_mps = m.speed_mps / o.speed_scale;
    // Body rates of the ZYX attitude: ω = (ṙ - sin p ψ̇, cos r ṗ + sin r cos p ψ̇,
    // -sin r ṗ + cos r cos p ψ̇).
    double roll, pitch, roll_rate, pitch_rate;
    tilt_at(m.t_s, &roll, &pitch, &roll_rate, &pitch_rate);
    const double psi_dot = m.yaw_rate_radps;
    meas.roll_rate_radps = roll_rate - std::sin(pitch) * psi_dot;
    meas.pitch_rate_radps =
        std::cos(roll) * pitch_rate + std::sin(roll) * std::cos(pitch) * psi_dot;
    meas.yaw_rate_radps = -std::sin(roll) * pitch_rate +
                          std::cos(roll) * std::cos(pitch) * psi_dot + o.gyro_bias_radps;
    measured.push_back(meas);
  }
  s.true_motion = truth_motion;
  const DeadReckoningTable truth_dr(truth_motion);
  // The accelerometer's specific force R^T (a - g) of the planar drive (z = 0): the
  // acceleration along the heading and the centripetal v θ̇ across it.
  for (size_t i = 0; i < measured.size(); ++i) {
    const double t = i / o.imu_rate_hz;
    const double v = truth_motion[i].speed_mps, w = truth_motion[i].yaw_rate_radps;
    const double v_dot = o.constant_motion ? 0.0 : 2.0 * 0.7 * std::cos(0.7 * t + ph1);
    const double theta = truth_dr.PoseAt(truth_motion[i].t_s).theta_rad;
    const Eigen::Vector3d a(v_dot * std::cos(theta) - v * w * std::sin(theta),
                            v_dot * std::sin(theta) + v * w * std::cos(theta), 0.0);
    double roll, pitch, unused_rate;
    tilt_at(truth_motion[i].t_s, &roll, &pitch, &unused_rate, &unused_rate);
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    measured[i].specific_force_mps2 = r.transpose() * (a - Eigen::Vector3d(0, 0, -kGravity));
  }

  // Landmarks ahead of the path: on the ground (z = -h, bumps) and some above it.
  const double h = s.truth.path_height_m;
  std::vector<Eigen::Vector3d> landmarks;
  for (int i = 0; i < o.num_landmarks; ++i) {
    const double t = truth_dr.start_s() + rng.Uniform(0, o.duration_s);
    const PathSample p = truth_dr.PoseAt(t);
    const double fwd = rng.Uniform(6.0, 30.0), lat = rng.Uniform(-10.0, 10.0);
    const double up = rng.Uniform() < 0.7 ? rng.Uniform(-0.1, 0.1) : rng.Uniform(0.0, 3.0);
    landmarks.emplace_back(p.x_m + std::cos(p.theta_rad) * fwd - std::sin(p.theta_rad) * lat,
                           p.y_m + std::sin(p.theta_rad) * fwd + std::cos(p.theta_rad) * lat,
                           -h + up);
  }

  // Frames: camera clock stamps; a frame stamped t was taken at IMU time t + offset.
  const Eigen::Isometry3d robot_from_cam = s.truth.cam_from_robot.inverse();
  const int n_cam = static_cast<int>((o.duration_s - 1.0) * o.camera_rate_hz);
  s.problem.tracks.assign(landmarks.size(), Track());
  for (int k = 0; k < n_cam; ++k) {
    const double stamp = 100.5 + k / o.camera_rate_hz;
    s.problem.keyframe_stamps_s.push_back(stamp);
    const PathSample p = truth_dr.PoseAt(stamp + o.time_offset_s);
    s.truth_poses_at_keyframes.push_back(p);
    double roll, pitch, unused_rate;
    tilt_at(stamp + o.initial_time_offset_s, &roll, &pitch, &unused_rate, &unused_rate);
    s.truth_tilt_at_keyframes.emplace_back(roll, pitch);
    tilt_at(stamp + o.time_offset_s, &roll, &pitch, &unused_rate, &unused_rate);
    Eigen::Isometry3d world_from_robot = Eigen::Isometry3d::Identity();
    world_from_robot.linear() = (Eigen::AngleAxisd(p.theta_rad, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
    world_from_robot.translation() = Eigen::Vector3d(p.x_m, p.y_m, 0.0);
    const Eigen::Isometry3d cam_from_world = (world_from_robot * robot_from_cam).inverse();
    for (size_t l = 0; l < landmarks.size(); ++l) {
      const Eigen::Vector3d pc = cam_from_world * landmarks[l];
      if (pc.z() < 2.0 || pc.z() > 40.0) continue;
      const double u = cam.fx * pc.x() / pc.z() + cam.cx;
      const double v = cam.fy * pc.y() / pc.z() + cam.cy;
      if (u < 0 || v < 0 || u > cam.width - 1 || v > cam.height - 1) continue;
      TrackObservation ob;
      ob.keyframe = k;
      ob.pixel =
          Eigen::Vector2d(u + o.pixel_noise_px * rng.Normal(), v + o.pixel_noise_px * rng.Normal());
      ob.depth_m = pc.z() + o.depth_noise_per_m2 * pc.z() * pc.z() * rng.Normal();
      s.problem.tracks[l].observations.push_back(ob);
    }
    if (o.ground_planes) {
      GroundPlaneMeasurement g;
      g.keyframe = k;
      g.normal_cam = cam_from_world.linear() * Eigen::Vector3d::UnitZ();
      g.distance_m = (world_from_robot * robot_from_cam).translation().z() + h;
      s.problem.ground_planes.push_back(g);
    }
  }

  s.problem.camera = cam;
  s.problem.motion = measured;
  Rig initial = s.truth;
  const Eigen::Vector3d axis = Eigen::Vector3d(0.6, -0.5, 0.8).normalized();
  Eigen::Isometry3d rfc = robot_from_cam;
  rfc.linear() = Eigen::AngleAxisd(o.rotation_error_rad, axis).toRotationMatrix() * rfc.linear();
  rfc.translation() += Eigen::Vector3d(o.position_error_m, -o.position_error_m,
                                       o.perturb_height ? o.position_error_m : 0.0);
  initial.cam_from_robot = rfc.inverse();
  initial.time_offset_s = o.initial_time_offset_s;
  s.problem.initial_rig = initial;
  return s;
}

}  // namespace roughlabel::calibration
