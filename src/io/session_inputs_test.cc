#include "roughlabel/io/session_inputs.h"

#include <gtest/gtest.h>

#include <cmath>

namespace roughlabel::io {
namespace {

CameraInfoData Info(double fx) {
  CameraInfoData info;
  info.width = 640;
  info.height = 480;
  info.K << fx + 1, 0, 321, 0, fx + 2, 241, 0, 0, 1;
  info.P << fx, 0, 320, -30, 0, fx, 240, 0, 0, 0, 1, 0;
  return info;
}

Rig RigWithCamera() {
  Rig rig;
  rig.camera = PinholeCamera{512, 272, 300, 301, 256, 136};
  return rig;
}

TEST(ApplyTopicOverrides, EmptyKeepsTheRigsTopic) {
  RigTopics topics;
  ApplyTopicOverrides(RigTopics{"", "/wheel_odom", "", "", "/info", "", ""}, &topics);
  EXPECT_EQ(topics.imu, RigTopics().imu);
  EXPECT_EQ(topics.odom, "/wheel_odom");
  EXPECT_EQ(topics.image, RigTopics().image);
  EXPECT_EQ(topics.depth, RigTopics().depth);
  EXPECT_EQ(topics.camera_info, "/info");
}

TEST(ResolveCamera, ProjectionFirst) {
  auto r = ResolveCamera(Info(500), RigWithCamera(), "s.bag");
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->source, CameraSource::kCameraInfoP);
  EXPECT_TRUE(r->from_camera_info());
  EXPECT_EQ(r->camera.fx, 500);
  EXPECT_EQ(r->camera.cx, 320);
  EXPECT_EQ(r->camera.tx, -30);
  EXPECT_EQ(r->camera.width, 640);
  EXPECT_EQ(r->size_source, "CameraInfo on " + RigTopics().camera_info);
}

TEST(ResolveCamera, AnImplausibleCameraInfoIsRefused) {
  auto huge = ResolveCamera(Info(1e300), RigWithCamera(), "s.bag");
  ASSERT_FALSE(huge.ok());
  EXPECT_EQ(huge.status().message(),
            "CameraInfo on " + RigTopics().camera_info +
                " in s.bag: its P gives focal lengths fx = 1e+300, fy = 1e+300 px must be in "
                "(0, 1e6]; fix the camera driver's calibration (or read another topic with "
                "--topic_camera_info)");
  CameraInfoData info = Info(500);
  info.P.setZero();
  info.K(0, 2) = 1e9;  // cx far outside the 640-pixel image
  auto far = ResolveCamera(info, RigWithCamera(), "s.bag");
  ASSERT_FALSE(far.ok());
  EXPECT_NE(far.status().message().find("its K gives principal point (1e+09, 241) px is far "
                                        "outside the 640x480 image"),
            std::string::npos);
}

TEST(PinholeCamera, PlausibleIntrinsics) {
  EXPECT_EQ(PinholeCamera({640, 480, 500, 500, 320, 240}).Implausibility(), "");
  EXPECT_EQ(PinholeCamera({640, 480, 1e6, 1, -640, 960}).Implausibility(), "");  // the edges
  EXPECT_NE(PinholeCamera({640, 480, 1e6 + 1, 500, 320, 240}).Implausibility(), "");
  EXPECT_NE(PinholeCamera({640, 480, 500, 0, 320, 240}).Implausibility(), "");
  EXPECT_NE(PinholeCamera({640, 480, 500, 500, -641, 240}).Implausibility(), "");
  EXPECT_NE(PinholeCamera({640, 480, 500, 500, 320, std::nan("")}).Implausibility(), "");
}

TEST(ResolveCamera, IntrinsicsWhenProjectionIsEmpty) {
  CameraInfoData info = Info(500);
  info.P.setZero();
  auto r = ResolveCamera(info, RigWithCamera(), "s.bag");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->source, CameraSource::kCameraInfoK);
  EXPECT_EQ(r->camera.fx, 501);
  EXPECT_EQ(r->camera.fy, 502);
  EXPECT_EQ(r->camera.cx, 321);
  EXPECT_EQ(r->camera.tx, 0);
}

TEST(ResolveCamera, RigCameraAtCameraInfoSizeOrItsOwn) {
  CameraInfoData info = Info(500);
  info.P.setZero();
  info.K.setZero();
  auto r = ResolveCamera(info, RigWithCamera(), "s.bag");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->source, CameraSource::kRig);
  EXPECT_FALSE(r->from_camera_info());
  EXPECT_EQ(r->camera.fx, 300);
  EXPECT_EQ(r->camera.width, 640);  // the frames are checked against CameraInfo's size
  auto no_info = ResolveCamera(std::nullopt, RigWithCamera(), "s.bag");
  ASSERT_TRUE(no_info.ok());
  EXPECT_EQ(no_info->camera.width, 512);
  EXPECT_EQ(no_info->size_source, "the rig's camera: block");
}

TEST(ResolveCamera, NoModelIsAnError) {
  auto r = ResolveCamera(std::nullopt, Rig(), "s.bag");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("no camera model: s.bag"), std::string::npos);
  EXPECT_NE(r.status().message().find(RigTopics().camera_info), std::string::npos);
}

}  // namespace
}  // namespace roughlabel::io
