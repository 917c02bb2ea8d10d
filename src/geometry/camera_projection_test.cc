#include "roughlabel/geometry/camera_projection.h"

#include <gtest/gtest.h>

#include <cmath>

#include "roughlabel/core/rig.h"

namespace roughlabel::geometry {
namespace {

Eigen::Isometry3d CameraAtOriginLookingForward() {
  Eigen::Isometry3d cam_from_robot = Eigen::Isometry3d::Identity();
  cam_from_robot.linear() = RobotFromOpticalRotation().transpose();
  return cam_from_robot;
}

TEST(CameraProjection, GroundPointAheadByHand) {
  // x_cam = (-y, -z, x) = (0, 2, 10); u = 512 + 500*0/10, v = 272 + 500*2/10 = 372.
  const PinholeCamera P{1024, 544, 500, 500, 512, 272};
  const auto px = ProjectRobotPoint(P, CameraAtOriginLookingForward(), {10, 0, -2});
  ASSERT_TRUE(px.has_value());
  EXPECT_DOUBLE_EQ(px->u, 512.0);
  EXPECT_DOUBLE_EQ(px->v, 372.0);
  EXPECT_DOUBLE_EQ(px->z_cam, 10.0);
  // One metre to the left (y = +1) is left in the image: u = 512 - 500/10 = 462.
  const auto left = ProjectRobotPoint(P, CameraAtOriginLookingForward(), {10, 1, -2});
  ASSERT_TRUE(left.has_value());
  EXPECT_DOUBLE_EQ(left->u, 462.0);
}

TEST(CameraProjection, BehindCameraIsRejected) {
  const PinholeCamera P{1024, 544, 500, 500, 512, 272};
  EXPECT_FALSE(ProjectRobotPoint(P, CameraAtOriginLookingForward(), {-1, 0, -2}).has_value());
  EXPECT_FALSE(ProjectRobotPoint(P, CameraAtOriginLookingForward(), {0, 0, -2}).has_value());
}

TEST(CameraProjection, ProjectionMatrixWithBaselineUsesAllColumns) {
  // A right stereo camera: P(0,3) = -fx * baseline.
  PinholeCamera P{1024, 544, 500, 500, 512, 272};
  P.tx = -500 * 0.2;
  const auto px = ProjectCameraPoint(P, {0, 0, 10});
  ASSERT_TRUE(px.has_value());
  EXPECT_DOUBLE_EQ(px->u, 512.0 - 10.0);
}

TEST(CameraProjection, InImageUsesPixelCentres) {
  EXPECT_TRUE(InImage(-0.5, 0, 10, 5));
  EXPECT_FALSE(InImage(-0.51, 0, 10, 5));
  EXPECT_TRUE(InImage(9.49, 4.49, 10, 5));
  EXPECT_FALSE(InImage(9.5, 0, 10, 5));
  EXPECT_FALSE(InImage(0, 4.5, 10, 5));
}

TEST(CameraProjection, ThesisTransposeIsNotTheInverse) {
  // IMU 0.5 m ahead and 1 m above the robot origin, yawed by 30 degrees.
  Eigen::Isometry3d robot_from_imu = Eigen::Isometry3d::Identity();
  robot_from_imu.linear() = Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()).matrix();
  robot_from_imu.translation() = Eigen::Vector3d(0.5, 0.0, 1.0);
  const Eigen::Isometry3d imu_from_robot = robot_from_imu.inverse();
  Eigen::Isometry3d cam_from_robot = CameraAtOriginLookingForward();
  cam_from_robot.translation() = Eigen::Vector3d(0.0, 1.5, 0.0);

  const Eigen::Vector3d x_imu(8.0, 1.0, -3.0);
  // Correct chain by hand: x_robot = R x_imu + t.
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  const Eigen::Vector3d x_robot(c * 8.0 - s * 1.0 + 0.5, s * 8.0 + c * 1.0, -3.0 + 1.0);
  const Eigen::Vector3d expected_cam = cam_from_robot * x_robot;
  const Eigen::Vector3d correct = CamFromImu(cam_from_robot, imu_from_robot) * x_imu;
  EXPECT_NEAR((correct - expected_cam).norm(), 0.0, 1e-12);

  const Eigen::Vector4d thesis = ThesisEq44Transpose(cam_from_robot, imu_from_robot, x_imu);
  // The transpose rotates the wrong way and puts t . x_imu into the homogeneous coordinate.
  EXPECT_NEAR(thesis.w(), 1.0 + 0.5 * 8.0 + 1.0 * -3.0, 1e-12);
  const Eigen::Vector3d thesis_euclidean = thesis.head<3>() / thesis.w();
  EXPECT_GT((thesis_euclidean - correct).norm(), 1.0);
  // With no translation and no rotation the two agree (the thesis's rig was nearly that).
  const Eigen::Vector4d same =
      ThesisEq44Transpose(cam_from_robot, Eigen::Isometry3d::Identity(), x_imu);
  EXPECT_NEAR((same.head<3>() - cam_from_robot * x_imu).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace roughlabel::geometry
