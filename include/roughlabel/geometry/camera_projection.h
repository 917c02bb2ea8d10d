// Rigid transforms and pinhole projection of robot-frame points (SPEC §1, §5; thesis §4.2).
// Pure: plain Eigen in, plain Eigen out.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

#include "roughlabel/core/camera.h"

namespace roughlabel::geometry {

// A pixel with the camera-frame depth of the point it came from.
struct PixelPoint {
  double u = 0.0;  // column, 0-based, pixel centres at integers
  double v = 0.0;  // row
  double z_cam = 0.0;
};

// cam_from_imu = cam_from_robot * imu_from_robot^-1: the transform the thesis's eq. 4.4
// means (its path points are in the IMU frame; ours are in the robot frame, so the label
// pipeline only needs cam_from_robot).
Eigen::Isometry3d CamFromImu(const Eigen::Isometry3d& cam_from_robot,
                             const Eigen::Isometry3d& imu_from_robot);

// Thesis eq. 4.4 taken literally: path_Mult = T_Novatel^Mult * (T_Novatel^IMU)^T * path_IMU,
// with the *transpose* of the 4x4 homogeneous matrix. Kept only so that a test can show
// that it differs from the inverse (SPEC §1): the transpose of [R t; 0 1] is [R^T 0; t^T 1],
// which moves the translation into the homogeneous row. Returns the homogeneous 4-vector.
Eigen::Vector4d ThesisEq44Transpose(const Eigen::Isometry3d& cam_from_robot,
                                    const Eigen::Isometry3d& imu_from_robot,
                                    const Eigen::Vector3d& x_imu);

// Projects a camera-frame point with the camera's 3x4 projection matrix P (eq. 4.5):
// p = P [x; 1], pixel = (p0 / p2, p1 / p2). nullopt when z_cam <= 0 (behind the camera) or
// p2 <= 0.
std::optional<PixelPoint> ProjectCameraPoint(const PinholeCamera& camera,
                                             const Eigen::Vector3d& x_cam);

// x_cam = cam_from_robot * x_robot, then ProjectCameraPoint.
std::optional<PixelPoint> ProjectRobotPoint(const PinholeCamera& camera,
                                            const Eigen::Isometry3d& cam_from_robot,
                                            const Eigen::Vector3d& x_robot);

// True when the pixel's nearest pixel centre lies in a width x height image, i.e.
// -0.5 <= u < width - 0.5 and -0.5 <= v < height - 0.5 (0-based pixel centres, SPEC §5).
bool InImage(double u, double v, int width, int height);

}  // namespace roughlabel::geometry
