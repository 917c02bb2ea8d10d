// The parameter blocks of the calibration factor graph (SPEC §8): contiguous double arrays,
// their sizes and element meanings fixed here for every cost function and the graph.
//   pose[3]       planar robot pose (x, y, θ) in the dead-reckoning frame at a keyframe time
//   rig[7]        robot_from_cam: Eigen quaternion (x, y, z, w) then the camera position in
//                 the robot frame (m); manifold ProductManifold<EigenQuaternionManifold,
//                 EuclideanManifold<3>>. cam_from_robot (SPEC §1) is its inverse.
//   offset[1]     time_offset_s: t_imu = t_cam + time_offset_s (SPEC §1)
//   landmark[3]   a point in the dead-reckoning frame (z up, robot origin at z = 0)
//   motion[2]     odometry speed scale (true speed = scale * measured) and gyro yaw-rate bias
//                 (true yaw rate = measured - bias), rad/s
//   tilt[3]       the body's height z (m) and tilt (roll, pitch, rad) at a keyframe time: the
//                 robot's attitude is R = Rz(θ) Ry(pitch) Rx(roll) (roll and pitch from the
//                 suspension and the terrain, which a planar model would fold into θ and the
//                 time offset), its origin at (x, y, z)
//   tilt_bias[2]  gyro roll- and pitch-rate biases (rad/s)
//   velocity[3]   the IMU's velocity in the dead-reckoning frame at a keyframe time (m/s)
//   accel_bias[3] the accelerometer bias in robot axes (m/s², measured = true + bias)
// Every residual is whitened (divided by its standard deviation).
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace roughlabel::calibration {

// Block sizes (the AutoDiffCostFunction template arguments).
constexpr int kPoseSize = 3;
constexpr int kRigSize = 7;
constexpr int kRigTangentSize = 6;
constexpr int kOffsetSize = 1;
constexpr int kLandmarkSize = 3;
constexpr int kMotionSize = 2;
constexpr int kTiltSize = 3;
constexpr int kTiltBiasSize = 2;
constexpr int kVelocitySize = 3;
constexpr int kAccelBiasSize = 3;

// Element indices.
constexpr int kPoseX = 0, kPoseY = 1, kPoseTheta = 2;     // pose[3]
constexpr int kRigQuaternion = 0, kRigPosition = 4;       // rig[7]: x y z w, then x y z
constexpr int kSpeedScale = 0, kYawRateBias = 1;          // motion[2]
constexpr int kTiltZ = 0, kTiltRoll = 1, kTiltPitch = 2;  // tilt[3]
constexpr int kRollRateBias = 0, kPitchRateBias = 1;      // tilt_bias[2]

// The body attitude world_from_body = Rz(θ) Ry(pitch) Rx(roll) (ZYX, as the simulator and
// ROS) of a keyframe pose (x, y, θ) and tilt (z, roll, pitch).
template <typename T>
Eigen::Matrix<T, 3, 3> BodyAttitude(const T* pose, const T* tilt) {
  using std::cos;
  using std::sin;
  const T c_yaw = cos(pose[kPoseTheta]), s_yaw = sin(pose[kPoseTheta]);
  const T c_pitch = cos(tilt[kTiltPitch]), s_pitch = sin(tilt[kTiltPitch]);
  const T c_roll = cos(tilt[kTiltRoll]), s_roll = sin(tilt[kTiltRoll]);
  Eigen::Matrix<T, 3, 3> r;
  r << c_yaw * c_pitch, c_yaw * s_pitch * s_roll - s_yaw * c_roll,
      c_yaw * s_pitch * c_roll + s_yaw * s_roll,  //
      s_yaw * c_pitch, s_yaw * s_pitch * s_roll + c_yaw * c_roll,
      s_yaw * s_pitch * c_roll - c_yaw * s_roll,  //
      -s_pitch, c_pitch * s_roll, c_pitch * c_roll;
  return r;
}

}  // namespace roughlabel::calibration
