// The priors of the calibration graph (SPEC §8): the rig file's extrinsics, Gaussian priors on
// vector blocks, and the optional ground plane; with the rig block's manifold and the
// conversion of its tangent covariance to standard deviations. Parameter blocks:
// parameter_blocks.h.
#pragma once

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "roughlabel/calibration/parameter_blocks.h"

namespace roughlabel::calibration {

// Prior on robot_from_cam from the rig file's sigmas: rotation error as the angle-axis of
// q * q_prior^-1 (the left tangent of EigenQuaternionManifold, robot axes), position error in
// the robot frame. 6 residuals.
class RigPriorCost {
 public:
  RigPriorCost(const Eigen::Quaterniond& robot_from_cam_q, const Eigen::Vector3d& cam_position,
               double sigma_rotation_rad, double sigma_translation_m)
      : q_(robot_from_cam_q.normalized()),
        p_(cam_position),
        sigma_r_(sigma_rotation_rad),
        sigma_t_(sigma_translation_m) {}

  template <typename T>
  bool operator()(const T* rig, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(rig);
    const Eigen::Quaternion<T> e = q * q_.conjugate().cast<T>();
    const T wxyz[4] = {e.w(), e.x(), e.y(), e.z()};
    T aa[3];
    ceres::QuaternionToAngleAxis(wxyz, aa);
    for (int i = 0; i < 3; ++i) {
      residual[i] = aa[i] / sigma_r_;
      residual[3 + i] = (rig[kRigPosition + i] - p_[i]) / sigma_t_;
    }
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Quaterniond& q, const Eigen::Vector3d& p,
                                     double sigma_rotation_rad, double sigma_translation_m) {
    return new ceres::AutoDiffCostFunction<RigPriorCost, 6, kRigSize>(
        new RigPriorCost(q, p, sigma_rotation_rad, sigma_translation_m));
  }

 private:
  Eigen::Quaterniond q_;
  Eigen::Vector3d p_;
  double sigma_r_, sigma_t_;
};

// Gaussian prior on an N-vector block: (x - mean) / sigma, element-wise.
template <int N>
class VectorPriorCost {
 public:
  VectorPriorCost(const Eigen::Matrix<double, N, 1>& mean, const Eigen::Matrix<double, N, 1>& sigma)
      : mean_(mean), sigma_(sigma) {}
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    for (int i = 0; i < N; ++i) residual[i] = (x[i] - mean_[i]) / sigma_[i];
    return true;
  }
  static ceres::CostFunction* Create(const Eigen::Matrix<double, N, 1>& mean,
                                     const Eigen::Matrix<double, N, 1>& sigma) {
    return new ceres::AutoDiffCostFunction<VectorPriorCost<N>, N, N>(
        new VectorPriorCost<N>(mean, sigma));
  }

 private:
  Eigen::Matrix<double, N, 1> mean_, sigma_;
};

// Ground-plane factor (optional): the plane fitted to a keyframe's depth, n·x_cam + d = 0 with
// |n| = 1 and d > 0 (the camera's distance to the ground), against the ground of the planar
// model, z_robot = -path_height_m: n_pred = R_cam_from_robot e_z, d_pred = p_z + path_height_m.
// It makes the camera's height and tilt above the ground observable. 3 residuals (two tilt
// components of n in the optical frame, and d).
class GroundPlaneCost {
 public:
  GroundPlaneCost(const Eigen::Vector3d& normal_cam, double distance_m, double path_height_m,
                  double sigma_normal, double sigma_distance_m)
      : n_(normal_cam.normalized()),
        d_(distance_m),
        h_(path_height_m),
        sigma_n_(sigma_normal),
        sigma_d_(sigma_distance_m) {}

  template <typename T>
  bool operator()(const T* rig, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(rig);
    const Eigen::Matrix<T, 3, 1> n_pred = q.conjugate() * Eigen::Matrix<T, 3, 1>(T(0), T(0), T(1));
    residual[0] = (n_pred.x() - n_.x()) / sigma_n_;
    residual[1] = (n_pred.z() - n_.z()) / sigma_n_;
    residual[2] = (rig[kRigPosition + 2] + h_ - d_) / sigma_d_;  // camera z
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& normal_cam, double distance_m,
                                     double path_height_m, double sigma_normal,
                                     double sigma_distance_m) {
    return new ceres::AutoDiffCostFunction<GroundPlaneCost, 3, kRigSize>(
        new GroundPlaneCost(normal_cam, distance_m, path_height_m, sigma_normal, sigma_distance_m));
  }

 private:
  Eigen::Vector3d n_;
  double d_, h_, sigma_n_, sigma_d_;
};

// The manifold of the rig block.
ceres::Manifold* NewRigManifold();

// Standard deviations of the rig block from its 6x6 tangent-space covariance (row-major):
// rotation about the robot axes (rad), then the camera position (m). EigenQuaternionManifold's
// tangent is half the rotation vector (Plus: q = [cos|d|, sin|d| d/|d|] * x turns by 2|d|), so
// the rotation sigmas are twice the tangent's.
std::array<double, 6> RigSigmasFromTangentCovariance(const double* covariance_6x6);

}  // namespace roughlabel::calibration
