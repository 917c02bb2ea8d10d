#include "roughlabel/io/rig_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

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

TEST(RigIo, VehicleWidthIsOptionalAndRoundTrips) {
  auto rig = ParseRigYaml(kRig, "rig.yaml");
  ASSERT_TRUE(rig.ok());
  EXPECT_EQ(rig->vehicle_width_m, 0.0);
  EXPECT_EQ(RigToYaml(*rig).find("vehicle_width_m"), std::string::npos);
  auto wide = ParseRigYaml(std::string(kRig) + "vehicle_width_m: 1.6\n", "rig.yaml");
  ASSERT_TRUE(wide.ok()) << wide.status().message();
  EXPECT_DOUBLE_EQ(wide->vehicle_width_m, 1.6);
  auto again = ParseRigYaml(RigToYaml(*wide), "resolved.yaml");
  ASSERT_TRUE(again.ok());
  EXPECT_DOUBLE_EQ(again->vehicle_width_m, 1.6);
  const auto bad = ParseRigYaml(std::string(kRig) + "vehicle_width_m: 0\n", "rig.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("`vehicle_width_m`"), std::string::npos)
      << bad.status().message();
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

TEST(RigIo, ReadsKalibrsDistortionAndRoundTripsALens) {
  const std::string kalibr = R"(
cam0:
  T_cam_imu: [[0, -1, 0, 0], [0, 0, -1, 0], [1, 0, 0, 0], [0, 0, 0, 1]]
  camera_model: pinhole
  distortion_coeffs: [-0.28, 0.07, 0.0002, -0.0001]
  distortion_model: radtan
  intrinsics: [600.0, 601.0, 511.5, 271.5]
  resolution: [1024, 544]
)";
  auto rig = ParseRigYaml(kalibr, "camchain.yaml");
  ASSERT_TRUE(rig.ok()) << rig.status().message();
  EXPECT_EQ(rig->distortion_model, "radtan");
  EXPECT_EQ(rig->distortion_coeffs, (std::vector<double>{-0.28, 0.07, 0.0002, -0.0001}));
  // Our YAML keeps the lens in the camera block (the calibration's rig of a Kalibr input).
  const std::string yaml = RigToYaml(*rig);
  EXPECT_NE(yaml.find("cy: 271.5, distortion_model: radtan, distortion_coeffs: [-0.28"),
            std::string::npos)
      << yaml;
  auto again = ParseRigYaml(yaml, "resolved.yaml");
  ASSERT_TRUE(again.ok()) << again.status().message();
  EXPECT_EQ(again->distortion_model, "radtan");
  EXPECT_EQ(again->distortion_coeffs, rig->distortion_coeffs);
  // A rig without a lens writes none (its file stays as it was).
  auto plain = ParseRigYaml(kRig, "rig.yaml");
  ASSERT_TRUE(plain.ok());
  EXPECT_TRUE(plain->distortion_model.empty() && plain->distortion_coeffs.empty());
  EXPECT_EQ(RigToYaml(*plain).find("distortion"), std::string::npos);

  for (const auto& [text, key] : std::vector<std::pair<std::string, std::string>>{
           {Replace(kalibr, "  distortion_model: radtan\n", ""), "cam0.distortion_model"},
           {Replace(kalibr, "[-0.28, 0.07, 0.0002, -0.0001]", "[-0.28, .nan]"),
            "cam0.distortion_coeffs"},
           {Replace(kalibr, "camera_model: pinhole", "camera_model: omni"), "cam0.camera_model"},
           {Replace(kRig, "cy: 271.5}", "cy: 271.5, distortion_coeffs: [0.1]}"),
            "camera.distortion_model"}}) {
    const auto bad = ParseRigYaml(text, "r.yaml");
    ASSERT_FALSE(bad.ok()) << key;
    EXPECT_NE(bad.status().message().find("`" + key + "`"), std::string::npos)
        << bad.status().message();
  }
}

TEST(RigIo, KeysOfTheWrongKindAreErrorsNotExceptions) {
  const auto map_topic = ParseRigYaml(
      "cam0:\n  T_cam_imu: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n  rostopic: {a: 1}\n",
      "camchain.yaml");
  ASSERT_FALSE(map_topic.ok());
  EXPECT_NE(map_topic.status().message().find("`cam0.rostopic` must be a single value"),
            std::string::npos)
      << map_topic.status().message();
  const auto list_gravity =
      ParseRigYaml(Replace(kRig, "gravity_mps2: 9.81", "gravity_mps2: [9]"), "rig.yaml");
  ASSERT_FALSE(list_gravity.ok());
  EXPECT_NE(list_gravity.status().message().find("`gravity_mps2` must be a single value"),
            std::string::npos);
  const auto scalar_camera = ParseRigYaml(
      Replace(kRig, "camera: {width: 1024, height: 544, fx: 600, fy: 601, cx: 511.5, cy: 271.5}",
              "camera: 3"),
      "rig.yaml");
  ASSERT_FALSE(scalar_camera.ok());
  EXPECT_NE(scalar_camera.status().message().find("`camera` must be a mapping"), std::string::npos)
      << scalar_camera.status().message();
  EXPECT_FALSE(ParseRigYaml("cam0: [1, 2]\n", "camchain.yaml").ok());
  EXPECT_FALSE(ParseRigYaml("cam0: {T_cam_imu: 5}\n", "camchain.yaml").ok());
}

TEST(RigIo, DuplicateKeysAreRefused) {
  const auto twice = ParseRigYaml(std::string(kRig) + "gravity_mps2: 3.7\n", "rig.yaml");
  ASSERT_FALSE(twice.ok());
  EXPECT_NE(twice.status().message().find("key `gravity_mps2` appears twice"), std::string::npos)
      << twice.status().message();
  const auto nested =
      ParseRigYaml(Replace(kRig, "fx: 600, fy: 601", "fx: 600, fx: 601"), "rig.yaml");
  ASSERT_FALSE(nested.ok());
  EXPECT_NE(nested.status().message().find("`camera.fx` appears twice"), std::string::npos)
      << nested.status().message();
}

TEST(RigIo, AnAliasBombIsRefused) {
  std::string yaml = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i) {
    yaml += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) yaml += (k ? ", *a" : "*a") + std::to_string(i - 1);
    yaml += "]\n";
  }
  const auto bomb = ParseRigYaml(yaml, "bomb.yaml");
  ASSERT_FALSE(bomb.ok());
  EXPECT_NE(bomb.status().message().find("more than 100000 YAML nodes"), std::string::npos)
      << bomb.status().message();
}

TEST(RigIo, NonsenseValuesNameTheirKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"gravity_mps2: 9.81", "gravity_mps2: .nan"},
      {"gravity_mps2: 9.81", "gravity_mps2: 98.1"},
      {"path_height_m: 2.0", "path_height_m: -1"},
      {"path_height_m: 2.0", "path_height_m: .nan"},
      {"time_offset_s: 0.02", "time_offset_s: 11"},
      {"time_offset_s: 0.02", "time_offset_s: .inf"},
      {"fx: 600", "fx: 2e6"},
      {"fy: 601", "fy: -601"},
      {"cx: 511.5", "cx: 1e9"},
      {"cy: 271.5", "cy: .nan"},
      {"width: 1024", "width: 1000000"},
      {"rotation_rad: 0.01", "rotation_rad: .inf"},
      {"translation_m: 0.02", "translation_m: 0"},
      {"imu_from_robot: [1, 0, 0, 0.1", "imu_from_robot: [1, 0, 0, .nan"},
      {"image: /cam", "image: \"/cam era\""},
  };
  const std::vector<std::string> keys = {"gravity_mps2",
                                         "gravity_mps2",
                                         "path_height_m",
                                         "path_height_m",
                                         "time_offset_s",
                                         "time_offset_s",
                                         "camera.fx",
                                         "camera.fy",
                                         "camera.cx",
                                         "camera.cy",
                                         "camera.width",
                                         "sigmas.rotation_rad",
                                         "sigmas.translation_m",
                                         "imu_from_robot",
                                         "topics.image"};
  for (size_t i = 0; i < cases.size(); ++i) {
    const auto rig = ParseRigYaml(Replace(kRig, cases[i].first, cases[i].second), "rig.yaml");
    ASSERT_FALSE(rig.ok()) << cases[i].second;
    EXPECT_NE(rig.status().message().find("`" + keys[i]), std::string::npos)
        << cases[i].second << ": " << rig.status().message();
  }
  const auto kalibr = ParseRigYaml(
      "cam0:\n  T_cam_imu: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n"
      "  timeshift_cam_imu: 30\n",
      "camchain.yaml");
  ASSERT_FALSE(kalibr.ok());
  EXPECT_NE(kalibr.status().message().find("`cam0.timeshift_cam_imu`"), std::string::npos);
  EXPECT_FALSE(ParseRigYaml("cam0:\n  T_cam_imu: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n"
                            "  intrinsics: [0, 600, 320, 240]\n",
                            "camchain.yaml")
                   .ok());
}

TEST(RigIo, AnEmptyTopicRoundTrips) {
  auto rig = ParseRigYaml(kRig, "rig.yaml");
  ASSERT_TRUE(rig.ok());
  rig->topics.depth.clear();
  const auto back = ParseRigYaml(RigToYaml(*rig), "resolved.yaml");
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->topics.depth, "");
  EXPECT_EQ(back->topics.image, "/cam");
}

}  // namespace
}  // namespace roughlabel::io

namespace roughlabel::io {
namespace {

TEST(RigIo, StereoTopicsAreOptionalGoTogetherAndRoundTrip) {
  const std::string base = R"(topics: {imu: /imu, odom: /odom, image: /cam, depth: "",
         camera_info: /info, right_image: /right, right_camera_info: /right_info}
camera: {width: 1024, height: 544, fx: 600, fy: 600, cx: 511.5, cy: 271.5}
imu_from_robot: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
cam_from_robot: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
path_height_m: 2.0
gravity_mps2: 9.81
time_offset_s: 0.0
sigmas: {rotation_rad: 0.03, translation_m: 0.05, time_offset_s: 0.05}
)";
  auto rig = ParseRigYaml(base, "stereo.yaml");
  ASSERT_TRUE(rig.ok()) << rig.status().message();
  EXPECT_EQ(rig->topics.right_image, "/right");
  EXPECT_EQ(rig->topics.right_camera_info, "/right_info");
  EXPECT_TRUE(rig->topics.depth.empty());
  auto again = ParseRigYaml(RigToYaml(*rig), "again.yaml");
  ASSERT_TRUE(again.ok()) << again.status().message() << RigToYaml(*rig);
  EXPECT_EQ(again->topics.right_image, "/right");
  EXPECT_EQ(again->topics.right_camera_info, "/right_info");
  // A right image without its CameraInfo (the baseline's source) is refused, naming both.
  std::string alone = base;
  alone.replace(alone.find(", right_camera_info: /right_info"), 32, "");
  auto bad = ParseRigYaml(alone, "alone.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("`topics.right_camera_info`"), std::string::npos)
      << bad.status().message();
  // A rig without them writes no stereo keys (its bytes are unchanged).
  Rig mono;
  EXPECT_EQ(RigToYaml(mono).find("right_image"), std::string::npos);
}

}  // namespace
}  // namespace roughlabel::io
