#include "roughlabel/imu/mounting_check.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace roughlabel::imu {
namespace {

std::vector<ImuSample> AtRest(const Eigen::Vector3d& accel_imu, int n = 10) {
  std::vector<ImuSample> imu(n);
  for (int i = 0; i < n; ++i) {
    imu[i].t_s = i * 0.01;
    // +-1 m/s^2 of "driving" along imu x that averages out.
    imu[i].accel_mps2 = accel_imu + Eigen::Vector3d(i % 2 == 0 ? 1.0 : -1.0, 0, 0);
  }
  return imu;
}

bool Contains(const Status& s, const std::string& text) {
  return s.message().find(text) != std::string::npos;
}

TEST(ImuMounting, LevelIdentityMountIsAccepted) {
  const GravityDirection g =
      MeasureGravityDirection(AtRest({0, 0, 9.81}), Eigen::Matrix3d::Identity());
  EXPECT_EQ(g.samples, 10);
  EXPECT_NEAR(g.mean_specific_force_robot_mps2.z(), 9.81, 1e-12);
  EXPECT_NEAR(g.mean_specific_force_robot_mps2.x(), 0.0, 1e-12);
  EXPECT_NEAR(g.angle_from_up_deg, 0.0, 1e-9);
  EXPECT_TRUE(CheckImuMounting(g, "bag", ImuMountingOptions()).ok());
}

TEST(ImuMounting, UpsideDownImuIsRefusedWithTheFix) {
  // The IMU is mounted upside down (it reads -g on its z) but the rig says identity.
  const GravityDirection g =
      MeasureGravityDirection(AtRest({0, 0, -9.81}), Eigen::Matrix3d::Identity());
  EXPECT_NEAR(g.angle_from_up_deg, 180.0, 1e-9);
  const Status s = CheckImuMounting(g, "s.bag", ImuMountingOptions());
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Contains(s, "along robot -z (180 deg from +z")) << s.message();
  EXPECT_TRUE(Contains(s, "missing a 180 deg rotation about the robot's x axis")) << s.message();
}

TEST(ImuMounting, GravityOnYNeedsA90DegRotationAboutX) {
  // Rx(+90 deg) takes +y to +z: (0, cos 90, sin 90).
  EXPECT_EQ(FixingRotation({0, 9.81, 0}), "a 90 deg rotation about the robot's x axis");
  EXPECT_EQ(FixingRotation({0, -9.81, 0}), "a -90 deg rotation about the robot's x axis");
  // Ry(-90 deg) takes +x to +z: (cos, 0, -sin(-90)) = (0, 0, 1).
  EXPECT_EQ(FixingRotation({1, 0, 0}), "a -90 deg rotation about the robot's y axis");
  // Near an axis (the vehicle's own tilt on top): the quarter or half turn for that axis.
  EXPECT_EQ(FixingRotation({0.133, 0.152, -9.8}), "a 180 deg rotation about the robot's x axis");
  EXPECT_EQ(FixingRotation({0.5, 9.8, 0.3}), "a 90 deg rotation about the robot's x axis");
  // Far from every axis: the shortest rotation, about the axis d x z.
  EXPECT_EQ(FixingRotation({0, 1, 1}), "a 45 deg rotation about the robot's x axis");
  EXPECT_EQ(FixingRotation({1, 1, 0}),
            "a 90 deg rotation about the robot-frame axis (0.707, -0.707, 0)");
  const GravityDirection g =
      MeasureGravityDirection(AtRest({0, 9.81, 0}), Eigen::Matrix3d::Identity());
  EXPECT_NEAR(g.angle_from_up_deg, 90.0, 1e-9);
  EXPECT_EQ(NearestAxisName(g.mean_specific_force_robot_mps2), "+y");
  EXPECT_FALSE(CheckImuMounting(g, "bag", ImuMountingOptions()).ok());
}

TEST(ImuMounting, TheRigsRotationIsApplied) {
  // An IMU rolled by 90 deg, with a rig that says so: robot_from_imu = Rx(90 deg) takes the
  // IMU's +y reading onto robot +z.
  const Eigen::Matrix3d robot_from_imu =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const GravityDirection g = MeasureGravityDirection(AtRest({0, 9.81, 0}), robot_from_imu);
  EXPECT_NEAR(g.angle_from_up_deg, 0.0, 1e-6);
  EXPECT_TRUE(CheckImuMounting(g, "bag", ImuMountingOptions()).ok());
  EXPECT_EQ(NearestAxisName(ExpectedSpecificForceImu(robot_from_imu)), "+y");
}

TEST(ImuMounting, ThresholdAndNonFiniteSamples) {
  // 20 deg tilt: (sin 20, 0, cos 20) g, accepted at 30 deg, refused at 15.
  const double a = 20.0 * M_PI / 180.0;
  auto imu = AtRest({9.81 * std::sin(a), 0, 9.81 * std::cos(a)});
  imu[3].accel_mps2.x() = std::numeric_limits<double>::quiet_NaN();  // skipped
  imu[4].accel_mps2.x() = std::numeric_limits<double>::quiet_NaN();  // (keeps +-1 balanced)
  const GravityDirection g = MeasureGravityDirection(imu, Eigen::Matrix3d::Identity());
  EXPECT_EQ(g.samples, 8);
  EXPECT_NEAR(g.angle_from_up_deg, 20.0, 1e-9);
  EXPECT_TRUE(CheckImuMounting(g, "bag", ImuMountingOptions()).ok());
  ImuMountingOptions strict;
  strict.max_angle_deg = 15.0;
  EXPECT_FALSE(CheckImuMounting(g, "bag", strict).ok());
  EXPECT_TRUE(CheckImuMounting(GravityDirection(), "bag", strict).ok());  // nothing measured
  strict.max_angle_deg = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(strict.Check().ok());
}

}  // namespace
}  // namespace roughlabel::imu
