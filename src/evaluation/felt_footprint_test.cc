#include "roughlabel/evaluation/felt_footprint.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace roughlabel::evaluation {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

TEST(FeltFootprint, PlanarPoseAtInterpolatesAndWrapsTheHeading) {
  const Path path = {{0.0, 0.0, 0.0, 3.0}, {2.0, 4.0, -2.0, -3.0}};
  PathSample pose;
  ASSERT_TRUE(PlanarPoseAt(path, 0.5, &pose));
  EXPECT_DOUBLE_EQ(pose.x_m, 1.0);
  EXPECT_DOUBLE_EQ(pose.y_m, -0.5);
  // 3 -> -3 rad is 2 pi - 6 = 0.283 rad the short way (through pi), not -6 rad.
  EXPECT_NEAR(pose.theta_rad, 3.0 + 0.25 * (2.0 * M_PI - 6.0), 1e-12);
  ASSERT_TRUE(PlanarPoseAt(path, 2.0, &pose));  // the last stamp is inside
  EXPECT_DOUBLE_EQ(pose.x_m, 4.0);
  ASSERT_TRUE(PlanarPoseAt(path, 0.0, &pose));
  EXPECT_DOUBLE_EQ(pose.y_m, 0.0);
  EXPECT_FALSE(PlanarPoseAt(path, -0.1, &pose));
  EXPECT_FALSE(PlanarPoseAt(path, 2.1, &pose));
  EXPECT_FALSE(PlanarPoseAt(path, std::nan(""), &pose));
  EXPECT_FALSE(PlanarPoseAt({}, 0.0, &pose));
}

// A camera 2 m above the world origin looking straight down (cam x = world x, cam y = world
// -y, cam z = world -z), fx = fy = 1, principal point (1, 1): pixel (u, v) at range 2 m sees the
// ground point (2 (u - 1), -2 (v - 1)).
struct DownCamera {
  PinholeCamera camera{3, 3, 1.0, 1.0, 1.0, 1.0};
  Eigen::Isometry3d world_from_cam = [] {
    Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
    w.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
    w.translation() = Eigen::Vector3d(0.0, 0.0, 2.0);
    return w;
  }();
  cv::Mat range{3, 3, CV_32FC1, cv::Scalar(2.0f)};
};

TEST(FeltFootprint, CountsTheGroundUnderTheVehicleAtThePointsTime) {
  const DownCamera d;
  // Driving along +x at 2 m/s: at 10.5 s the robot is at (1, 0) heading 0.
  const Path path = {{10.0, 0.0, 0.0, 0.0}, {11.0, 2.0, 0.0, 0.0}};
  cv::Mat time(3, 3, CV_32FC1, cv::Scalar(0.5f));  // frame at 10 s
  time.at<float>(0, 0) = kNaN;                     // unlabeled
  time.at<float>(0, 2) = 5.0f;                     // 15 s: after the true path ends
  FeltCounts counts;
  ASSERT_TRUE(
      AccumulateFelt(time, d.range, d.camera, d.world_from_cam, 10.0, path, FeltOptions{}, &counts)
          .ok());
  // Seen points relative to (1, 0): row v = 1 sees along -3, -1, +1 (u = 0, 1, 2), lateral 0;
  // rows 0 and 2 see lateral +2 and -2. Inside |along| <= 1, |lateral| <= 0.7: (1, 1), (2, 1).
  EXPECT_EQ(counts.bins[0].timed, 7);  // 9 - unlabeled - untimed
  EXPECT_EQ(counts.bins[0].felt, 2);
  EXPECT_EQ(counts.untimed, 1);
  EXPECT_EQ(counts.images, 1);
  EXPECT_DOUBLE_EQ(*counts.All().precision(), 2.0 / 7.0);
  // A longer vehicle reaches the pixel 3 m behind; a wider one the side rows.
  FeltCounts longer;
  ASSERT_TRUE(
      AccumulateFelt(time, d.range, d.camera, d.world_from_cam, 10.0, path, {0.7, 3.0}, &longer)
          .ok());
  EXPECT_EQ(longer.bins[0].felt, 3);
  FeltCounts wider;
  ASSERT_TRUE(
      AccumulateFelt(time, d.range, d.camera, d.world_from_cam, 10.0, path, {2.0, 1.0}, &wider)
          .ok());
  EXPECT_EQ(wider.bins[0].felt, 5);  // (1,0) (2,0) (1,2) (2,2) (1,1) (2,1) less the untimed (2,0)
}

TEST(FeltFootprint, TheHeadingTurnsTheRectangle) {
  const DownCamera d;
  // Driving along +y: at 10.5 s the robot is at (0, -1) heading +90 deg; the pixel (1, 1)
  // sees (0, 0), 1 m ahead: felt. The pixel (2, 1) sees (2, 0): 2 m to the right, not felt
  // (it was felt when the robot drove along x).
  const Path path = {{10.0, 0.0, -2.0, M_PI / 2}, {11.0, 0.0, 0.0, M_PI / 2}};
  const cv::Mat time(3, 3, CV_32FC1, cv::Scalar(0.5f));
  FeltCounts counts;
  ASSERT_TRUE(
      AccumulateFelt(time, d.range, d.camera, d.world_from_cam, 10.0, path, FeltOptions{}, &counts)
          .ok());
  // Seen y: row 0 -> 2, row 1 -> 0, row 2 -> -2; relative along = y + 1: 3, 1, -1. Lateral
  // = -x: only column 1 (x = 0) is within 0.7 m. Felt: (1, 1) and (1, 2).
  EXPECT_EQ(counts.bins[0].timed, 9);
  EXPECT_EQ(counts.bins[0].felt, 2);
}

TEST(FeltFootprint, BinsByTheTruthRangeAndSkipsPixelsWithoutTruth) {
  DownCamera d;
  d.range.at<float>(1, 1) = kNaN;   // sky: no truth, not counted
  d.range.at<float>(1, 2) = 12.0f;  // 10-20 m bin
  const Path path = {{10.0, 0.0, 0.0, 0.0}, {11.0, 2.0, 0.0, 0.0}};
  const cv::Mat time(3, 3, CV_32FC1, cv::Scalar(0.5f));
  FeltCounts counts;
  ASSERT_TRUE(
      AccumulateFelt(time, d.range, d.camera, d.world_from_cam, 10.0, path, FeltOptions{}, &counts)
          .ok());
  EXPECT_EQ(counts.bins[0].timed, 7);
  EXPECT_EQ(counts.bins[2].timed, 1);
  // (2, 1) at 12 m sees (12, 0): 11 m ahead of the robot, not felt.
  EXPECT_EQ(counts.bins[2].felt, 0);
  EXPECT_EQ(counts.All().timed, 8);
  EXPECT_EQ(counts.unscored, 1);
}

TEST(FeltFootprint, BadImagesAreErrors) {
  const DownCamera d;
  const Path path = {{10.0, 0.0, 0.0, 0.0}, {11.0, 2.0, 0.0, 0.0}};
  FeltCounts counts;
  const cv::Mat small(2, 3, CV_32FC1, cv::Scalar(0.5f));
  const Status size = AccumulateFelt(small, d.range, d.camera, d.world_from_cam, 10.0, path,
                                     FeltOptions{}, &counts);
  ASSERT_FALSE(size.ok());
  EXPECT_NE(size.message().find("differ in size"), std::string::npos) << size.message();
  const cv::Mat bytes(3, 3, CV_8UC1, cv::Scalar(1));
  EXPECT_FALSE(
      AccumulateFelt(bytes, d.range, d.camera, d.world_from_cam, 10.0, path, FeltOptions{}, &counts)
          .ok());
  PinholeCamera no_focal = d.camera;
  no_focal.fx = 0.0;
  const cv::Mat time(3, 3, CV_32FC1, cv::Scalar(0.5f));
  EXPECT_FALSE(
      AccumulateFelt(time, d.range, no_focal, d.world_from_cam, 10.0, path, FeltOptions{}, &counts)
          .ok());
  EXPECT_EQ(counts.images, 0);
  EXPECT_FALSE(counts.All().precision().has_value());
}

}  // namespace
}  // namespace roughlabel::evaluation
