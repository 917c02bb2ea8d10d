#include "roughlabel/io/rig_io.h"

#include <gtest/gtest.h>

#include <cmath>

namespace roughlabel::io {
namespace {

const char* kRig = R"(
topics: {imu: /imu/data, odom: /odom, image: /cam, depth: /depth, camera_info: /info}
camera: {width: 1024, height: 544, fx: 600, fy: 601, cx: 511.5, cy: 271.5}
imu_from_robot: [1, 0, 0, 0.1,  0, 1, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1]
cam_from_robot: [0, -1, 0, 0,  0, 0, -1, 0.25,  1, 0, 0, 0,  0, 0, 0, 1]
path_height_m: 2.0
gravity_mps2: 9.81
time_offset_s: 0.02
sigmas: {rotation_rad: 0.01, translation_m: 0.02, time_offset_s: 0.03}
)";

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

TEST(RigIo, ParsesEveryKey) {
  auto rig = ParseRigYaml(kRig, "rig.yaml");
  ASSERT_TRUE(rig.ok()) << rig.status().message();
  EXPECT_EQ(rig->topics.camera_info, "/info");
  EXPECT_DOUBLE_EQ(rig->camera.fy, 601);
  EXPECT_DOUBLE_EQ(rig->imu_from_robot.translation().x(), 0.1);
  // cam_from_robot maps the robot's forward axis to the optical axis.
  const Eigen::Vector3d forward = rig->cam_from_robot.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR((forward - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(rig->time_offset_s, 0.02);
  EXPECT_DOUBLE_EQ(rig->sigmas.translation_m, 0.02);
}

TEST(RigIo, RoundTripsThroughYaml) {
  auto rig = ParseRigYaml(kRig, "rig.yaml");
  ASSERT_TRUE(rig.ok());
  auto again = ParseRigYaml(RigToYaml(*rig), "resolved.yaml");
  ASSERT_TRUE(again.ok()) << again.status().message();
  EXPECT_TRUE(again->cam_from_robot.isApprox(rig->cam_from_robot, 1e-15));
  EXPECT_EQ(again->topics.image, "/cam");
  EXPECT_DOUBLE_EQ(again->time_offset_s, 0.02);
}

TEST(RigIo, MissingAndUnknownKeysAreNamed) {
  auto missing = ParseRigYaml(Replace(kRig, "path_height_m: 2.0\n", ""), "rig.yaml");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("missing key `path_height_m`"), std::string::npos);
  auto unknown = ParseRigYaml(std::string(kRig) + "pth_height_m: 2\n", "rig.yaml");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("unknown key `pth_height_m`"), std::string::npos);
  auto nested = ParseRigYaml(Replace(kRig, "fx: 600", "fxx: 600"), "rig.yaml");
  ASSERT_FALSE(nested.ok());
  EXPECT_NE(nested.status().message().find("`camera.fxx`"), std::string::npos);
}

TEST(RigIo, RejectsBadTransforms) {
  auto short_list = ParseRigYaml(
      Replace(kRig, "[1, 0, 0, 0.1,  0, 1, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1]", "[1, 0, 0]"),
      "rig.yaml");
  ASSERT_FALSE(short_list.ok());
  EXPECT_NE(short_list.status().message().find("16 numbers"), std::string::npos);
  auto not_rotation = ParseRigYaml(Replace(kRig, "[1, 0, 0, 0.1,", "[2, 0, 0, 0.1,"), "rig.yaml");
  ASSERT_FALSE(not_rotation.ok());
  EXPECT_NE(not_rotation.status().message().find("not a rotation"), std::string::npos);
  EXPECT_FALSE(ParseRigYaml("topics: [", "broken.yaml").ok());
}

TEST(RigIo, ReadsKalibrCamchain) {
  const char* kalibr = R"(
cam0:
  T_cam_imu:
  - [0.0, -1.0, 0.0, 0.01]
  - [0.0, 0.0, -1.0, 0.02]
  - [1.0, 0.0, 0.0, 0.03]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: pinhole
  intrinsics: [600.0, 601.0, 511.5, 271.5]
  resolution: [1024, 544]
  rostopic: /camera/left/image_raw
  timeshift_cam_imu: -0.0125
)";
  auto rig = ParseRigYaml(kalibr, "camchain-imucam.yaml");
  ASSERT_TRUE(rig.ok()) << rig.status().message();
  EXPECT_DOUBLE_EQ(rig->time_offset_s, -0.0125);
  EXPECT_DOUBLE_EQ(rig->cam_from_robot.translation().z(), 0.03);
  EXPECT_DOUBLE_EQ(rig->camera.fy, 601.0);
  EXPECT_EQ(rig->camera.width, 1024);
  EXPECT_EQ(rig->topics.image, "/camera/left/image_raw");
  EXPECT_TRUE(rig->imu_from_robot.isApprox(Eigen::Isometry3d::Identity()));
}

}  // namespace
}  // namespace roughlabel::io
