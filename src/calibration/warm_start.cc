#include "warm_start.h"

#include <algorithm>

#include "roughlabel/calibration/motion_model.h"
#include "roughlabel/calibration/parameter_blocks.h"
#include "roughlabel/calibration/preintegration.h"

namespace roughlabel::calibration::internal {
namespace {

// The IMU velocity and the body height at t1 = t0 + dt carried by the accelerometer from the
// keyframe state at t0 (pose0, tilt0, v0) to the carried attitude at t1 (pose1, tilt1),
// integrated from the earlier of the two times (Forster's increments are in the body frame
// there): returns the velocity, sets *z1.
Eigen::Vector3d CarryVelocity(const DeadReckoningTable& dr, const CalibrationResult& r,
                              const Eigen::Vector3d& lever, const Eigen::Vector3d& g, double t0,
                              double t1, const double* pose0, const double* tilt0,
                              const double* pose1, const double* tilt1, const Eigen::Vector3d& v0,
                              double* z1) {
  const double dt = t1 - t0;
  const ImuPreintegration q = PreintegrateImu(
      dr, std::min(t0, t1), std::max(t0, t1),
      Eigen::Vector3d(r.tilt_bias_radps.x(), r.tilt_bias_radps.y(), r.gyro_bias_radps),
      r.accel_bias_mps2);
  const Eigen::Matrix3d r0 = BodyAttitude(pose0, tilt0);
  const Eigen::Matrix3d r1 = BodyAttitude(pose1, tilt1);
  const double imu_z0 = tilt0[kTiltZ] + (r0 * lever).z();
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
  *z1 = imu_z1 - (r1 * lever).z();
  return v1;
}

}  // namespace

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
    const std::array<double, 3> pose0 = {p.x_m, p.y_m, p.theta_rad};
    std::array<double, 3> pose1;
    PlanarIncrement<double> inc;
    CarryPlanar(dr, pose0.data(), p.t_s, t1, warm.motion.data(), pose1.data(), &inc);
    warm.poses.push_back(pose1);
    const Eigen::Vector3d& tilt = r.keyframe_tilts[k];
    const std::array<double, 3> tilt0 = {tilt.x(), tilt.y(), tilt.z()};
    const Eigen::Vector3d w =
        dr.GyroIntegral(std::min(p.t_s, t1), std::max(p.t_s, t1)) * (t1 >= p.t_s ? 1.0 : -1.0);
    std::array<double, 3> tilt1;
    CarryTilt(tilt0.data(), w, inc.dx_m, tilt1.data());
    if (!r.keyframe_velocities_mps.empty()) {
      // The height from the accelerometer's attitude at t1 with roll and pitch carried.
      const std::array<double, 3> attitude1 = {0.0, tilt1[kTiltRoll], tilt1[kTiltPitch]};
      const Eigen::Vector3d v1 =
          CarryVelocity(dr, r, lever, g, p.t_s, t1, pose0.data(), tilt0.data(), pose1.data(),
                        attitude1.data(), r.keyframe_velocities_mps[k], &tilt1[kTiltZ]);
      warm.velocities.push_back({v1.x(), v1.y(), v1.z()});
    }
    warm.tilts.push_back(tilt1);
  }
  warm.landmarks = std::move(landmarks);
  return warm;
}

}  // namespace roughlabel::calibration::internal
