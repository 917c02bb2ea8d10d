// The visual factors of the calibration graph (SPEC §8): a landmark's reprojection into an
// observing keyframe and its depth against the depth image, both through LandmarkInCamera.
// Parameter blocks: parameter_blocks.h.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "roughlabel/calibration/motion_model.h"
#include "roughlabel/calibration/parameter_blocks.h"
#include "roughlabel/calibration/propagation.h"
#include "roughlabel/core/camera.h"

namespace roughlabel::calibration {

// Where the camera of frame k was when it took its image: the frame's camera stamp t_k plus
// the time offset gives its IMU time; the pose there is the keyframe pose (at the fixed IMU
// time `keyframe_imu_time_s`) carried to that time by the motion model (motion_model.h:
// CarryPlanar with the speed scale and the yaw-rate bias, CarryTilt with the gyro's roll and
// pitch rates and the climb along the pitch; SPEC §8).
struct FrameTiming {
  const DeadReckoningTable* dr = nullptr;
  double frame_stamp_s = 0.0;        // camera clock
  double keyframe_imu_time_s = 0.0;  // IMU clock, where the keyframe pose variable lives
};

// A world point in the frame of a robot at (x, y, z) with attitude Rz(θ) Ry(pitch) Rx(roll):
// R^T (p_world - origin).
template <typename T>
Eigen::Matrix<T, 3, 1> WorldToRobot(const T& x, const T& y, const T& z, const T& theta,
                                    const T& roll, const T& pitch, const T* p_world) {
  const T c = cos(theta), s = sin(theta);
  const T ex = p_world[0] - x, ey = p_world[1] - y, ez = p_world[2] - z;
  const T ax = c * ex + s * ey, ay = -s * ex + c * ey;  // Rz^T
  const T cp = cos(pitch), sp = sin(pitch);
  const T bx = cp * ax - sp * ez, bz = sp * ax + cp * ez;  // Ry^T
  const T cr = cos(roll), sr = sin(roll);
  return Eigen::Matrix<T, 3, 1>(bx, cr * ay + sr * bz, -sr * ay + cr * bz);  // Rx^T
}

// The frame's robot pose at its true time (stamp + offset): the keyframe's pose and tilt
// carried from the keyframe variable's IMU time, as {x, y, θ, roll, pitch, z} (kCarried*).
// It depends on the keyframe's blocks and the globals only, not on the landmark: one value
// serves every observation of the frame (frame_carry.h computes it once per evaluation).
enum CarriedIndex { kCarriedX, kCarriedY, kCarriedTheta, kCarriedRoll, kCarriedPitch, kCarriedZ };
constexpr int kCarriedSize = 6;

template <typename T>
void CarryFrame(const FrameTiming& timing, const T* pose, const T* offset, const T* motion,
                const T* tilt, T* carried_frame) {
  const double t0 = timing.keyframe_imu_time_s;
  const T t = timing.frame_stamp_s + offset[0];
  T carried[kPoseSize];
  PlanarIncrement<T> inc;
  CarryPlanar(*timing.dr, pose, t0, t, motion, carried, &inc);
  const Eigen::Matrix<T, 3, 1> w = timing.dr->GyroIntegralAt(t) - timing.dr->GyroIntegralAt(T(t0));
  T carried_tilt[kTiltSize];
  CarryTilt(tilt, w, inc.dx_m, carried_tilt);
  carried_frame[kCarriedX] = carried[kPoseX];
  carried_frame[kCarriedY] = carried[kPoseY];
  carried_frame[kCarriedTheta] = carried[kPoseTheta];
  carried_frame[kCarriedRoll] = carried_tilt[kTiltRoll];
  carried_frame[kCarriedPitch] = carried_tilt[kTiltPitch];
  carried_frame[kCarriedZ] = carried_tilt[kTiltZ];
}

// A landmark in the camera's optical frame from the carried robot pose: world -> robot ->
// camera.
template <typename T>
Eigen::Matrix<T, 3, 1> CameraPointFromCarried(const T* carried, const T* rig, const T* landmark) {
  const Eigen::Matrix<T, 3, 1> p_robot =
      WorldToRobot(carried[kCarriedX], carried[kCarriedY], carried[kCarriedZ],
                   carried[kCarriedTheta], carried[kCarriedRoll], carried[kCarriedPitch], landmark);
  const Eigen::Map<const Eigen::Quaternion<T>> robot_from_cam_q(rig + kRigQuaternion);
  const Eigen::Map<const Eigen::Matrix<T, 3, 1>> cam_position(rig + kRigPosition);
  return robot_from_cam_q.conjugate() * (p_robot - cam_position);
}

// The landmark in the camera's optical frame at the frame's true time: CarryFrame, then
// CameraPointFromCarried.
template <typename T>
Eigen::Matrix<T, 3, 1> LandmarkInCamera(const FrameTiming& timing, const T* pose, const T* rig,
                                        const T* offset, const T* landmark, const T* motion,
                                        const T* tilt) {
  T carried[kCarriedSize];
  CarryFrame(timing, pose, offset, motion, tilt, carried);
  return CameraPointFromCarried(carried, rig, landmark);
}

// The reprojection residual of a camera point, in units of sigma_px (false: behind the
// camera).
template <typename T>
bool ReprojectionResidual(const PinholeCamera& camera, const Eigen::Vector2d& pixel,
                          double sigma_px, const Eigen::Matrix<T, 3, 1>& pc, T* residual) {
  if (!(ScalarValue(pc.z()) > 1e-6)) return false;  // behind the camera
  const T u = (camera.fx * pc.x() + camera.cx * pc.z() + camera.tx) / pc.z();
  const T v = (camera.fy * pc.y() + camera.cy * pc.z() + camera.ty) / pc.z();
  residual[0] = (u - pixel.x()) / sigma_px;
  residual[1] = (v - pixel.y()) / sigma_px;
  return true;
}

// Reprojection of a landmark into an observing frame, 2 residuals in units of sigma_px.
class ReprojectionCost {
 public:
  ReprojectionCost(const FrameTiming& timing, const PinholeCamera& camera,
                   const Eigen::Vector2d& pixel, double sigma_px)
      : timing_(timing), camera_(camera), pixel_(pixel), sigma_px_(sigma_px) {}

  template <typename T>
  bool operator()(const T* pose, const T* rig, const T* offset, const T* landmark, const T* motion,
                  const T* tilt, T* residual) const {
    const Eigen::Matrix<T, 3, 1> pc =
        LandmarkInCamera(timing_, pose, rig, offset, landmark, motion, tilt);
    return ReprojectionResidual(camera_, pixel_, sigma_px_, pc, residual);
  }

  static ceres::CostFunction* Create(const FrameTiming& timing, const PinholeCamera& camera,
                                     const Eigen::Vector2d& pixel, double sigma_px) {
    return new ceres::AutoDiffCostFunction<ReprojectionCost, 2, kPoseSize, kRigSize, kOffsetSize,
                                           kLandmarkSize, kMotionSize, kTiltSize>(
        new ReprojectionCost(timing, camera, pixel, sigma_px));
  }

 private:
  FrameTiming timing_;
  PinholeCamera camera_;
  Eigen::Vector2d pixel_;
  double sigma_px_;
};

// Standard deviation of a stereo depth measurement: sigma0 + k z² (stereo: k = σ_disp/(f b)).
inline double DepthSigma(double depth_m, double sigma0_m, double per_m2) {
  return sigma0_m + per_m2 * depth_m * depth_m;
}

// Depth of an observation (z in the optical frame) against the depth image, 1 residual.
class DepthCost {
 public:
  DepthCost(const FrameTiming& timing, double depth_m, double sigma_m)
      : timing_(timing), depth_m_(depth_m), sigma_m_(sigma_m) {}

  template <typename T>
  bool operator()(const T* pose, const T* rig, const T* offset, const T* landmark, const T* motion,
                  const T* tilt, T* residual) const {
    const Eigen::Matrix<T, 3, 1> pc =
        LandmarkInCamera(timing_, pose, rig, offset, landmark, motion, tilt);
    residual[0] = (pc.z() - depth_m_) / sigma_m_;
    return true;
  }

  static ceres::CostFunction* Create(const FrameTiming& timing, double depth_m, double sigma_m) {
    return new ceres::AutoDiffCostFunction<DepthCost, 1, kPoseSize, kRigSize, kOffsetSize,
                                           kLandmarkSize, kMotionSize, kTiltSize>(
        new DepthCost(timing, depth_m, sigma_m));
  }

 private:
  FrameTiming timing_;
  double depth_m_;
  double sigma_m_;
};

}  // namespace roughlabel::calibration
