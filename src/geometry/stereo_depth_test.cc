#include "roughlabel/geometry/stereo_depth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

namespace roughlabel::geometry {
namespace {

Eigen::Matrix<double, 3, 4> RightP(double fx, double tx) {
  Eigen::Matrix<double, 3, 4> P;
  P << fx, 0, 511.5, tx, 0, fx, 271.5, 0, 0, 0, 1, 0;
  return P;
}

TEST(StereoDepthTest, BaselineFromRosRightProjection) {
  // MultiSense-like: fx 600 px, B 0.21 m -> P[3] = -600 * 0.21 = -126.
  auto b = BaselineFromRightProjection(RightP(600.0, -126.0));
  ASSERT_TRUE(b.ok()) << b.status().message();
  EXPECT_NEAR(*b, 0.21, 1e-12);
  // A left P (no baseline), a swapped pair (P[3] > 0) and a zero fx are refused with a fix.
  for (const auto& P : {RightP(600.0, 0.0), RightP(600.0, 126.0), RightP(0.0, -126.0)}) {
    auto bad = BaselineFromRightProjection(P);
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.status().message().find("P[3] = -fx * B"), std::string::npos);
  }
}

TEST(StereoDepthTest, NumDisparitiesCoversTheMinimumRange) {
  // fx B / z_min = 600 * 0.21 / 1.5 = 84 px -> 96 (next multiple of 16).
  EXPECT_EQ(NumDisparitiesFor(600.0, 0.21, 1.5), 96);
  // 600 * 0.12 / 1.5 = 48 px exactly -> 48.
  EXPECT_EQ(NumDisparitiesFor(600.0, 0.12, 1.5), 48);
  // A tiny search still gets SGBM's minimum of 16.
  EXPECT_EQ(NumDisparitiesFor(100.0, 0.01, 10.0), 16);
}

TEST(StereoDepthTest, DepthFromDisparityHandWorked) {
  // z = fx B / d: 600 * 0.21 / 12.6 = 10 m; / 42 = 3 m.
  EXPECT_NEAR(DepthFromDisparity(12.6, 600.0, 0.21, 0.4, 40.0), 10.0, 1e-5);
  EXPECT_NEAR(DepthFromDisparity(42.0, 600.0, 0.21, 0.4, 40.0), 3.0, 1e-6);
  EXPECT_TRUE(std::isnan(DepthFromDisparity(0.0, 600.0, 0.21, 0.4, 40.0)));
  EXPECT_TRUE(std::isnan(DepthFromDisparity(-1.0, 600.0, 0.21, 0.4, 40.0)));
  // 2 px -> 63 m, beyond 40 m; 400 px -> 0.315 m, nearer than 0.4 m.
  EXPECT_TRUE(std::isnan(DepthFromDisparity(2.0, 600.0, 0.21, 0.4, 40.0)));
  EXPECT_TRUE(std::isnan(DepthFromDisparity(400.0, 600.0, 0.21, 0.4, 40.0)));
}

TEST(StereoDepthTest, FixedPointDisparityIsSixteenths) {
  cv::Mat d(1, 3, CV_16SC1);
  d.at<int16_t>(0, 0) = 42 * 16;  // 42 px -> 3 m
  d.at<int16_t>(0, 1) = -16;      // SGBM's invalid (minDisparity - 1) * 16
  d.at<int16_t>(0, 2) = 201;      // 12.5625 px -> 10.0299 m
  const cv::Mat z = DepthFromFixedPointDisparity(d, 600.0, 0.21, 0.4, 40.0);
  ASSERT_EQ(z.type(), CV_32FC1);
  EXPECT_NEAR(z.at<float>(0, 0), 3.0f, 1e-6);
  EXPECT_TRUE(std::isnan(z.at<float>(0, 1)));
  EXPECT_NEAR(z.at<float>(0, 2), 126.0 / 12.5625, 1e-4);
}

TEST(StereoDepthTest, SgbmRecoversAConstantShift) {
  // A random texture; the right camera sees every point 20 px to the left: z = 600 * 0.21 /
  // 20 = 6.3 m everywhere it can match.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> grey(0, 255);
  cv::Mat texture(120, 260, CV_8UC1);
  for (int v = 0; v < texture.rows; ++v) {
    for (int u = 0; u < texture.cols; ++u) texture.at<uint8_t>(v, u) = grey(rng);
  }
  cv::GaussianBlur(texture, texture, cv::Size(3, 3), 0.8);
  // r(u) = texture(u + 20) = l(u + 20): the texture point at left column u appears at right
  // column u - 20 (disparity 20 px).
  const cv::Mat l = texture.colRange(0, 220).clone();
  const cv::Mat r = texture.colRange(20, 240).clone();
  StereoMatcherOptions options;
  auto depth = ComputeStereoDepth(l, r, 600.0, 0.21, options);
  ASSERT_TRUE(depth.ok()) << depth.status().message();
  ASSERT_EQ(depth->size(), l.size());
  std::vector<float> valid;
  const int first_col = NumDisparitiesFor(600.0, 0.21, options.min_range_m);
  for (int v = 10; v < l.rows - 10; ++v) {
    for (int u = first_col; u < l.cols - 10; ++u) {
      const float z = depth->at<float>(v, u);
      if (std::isfinite(z)) valid.push_back(z);
    }
  }
  const double pixels = (l.rows - 20.0) * (l.cols - 10.0 - first_col);
  EXPECT_GT(valid.size(), 0.95 * pixels);
  std::sort(valid.begin(), valid.end());
  EXPECT_NEAR(valid[valid.size() / 2], 6.3, 0.01);
  EXPECT_NEAR(valid[valid.size() * 95 / 100], 6.3, 0.05);
  EXPECT_NEAR(valid[valid.size() * 5 / 100], 6.3, 0.05);
}

TEST(StereoDepthTest, RefusesMismatchedPairsAndBadOptions) {
  const cv::Mat a(40, 60, CV_8UC1, cv::Scalar(0)), b(40, 64, CV_8UC1, cv::Scalar(0));
  auto sizes = ComputeStereoDepth(a, b, 600.0, 0.21, {});
  ASSERT_FALSE(sizes.ok());
  EXPECT_NE(sizes.status().message().find("60x40"), std::string::npos);
  EXPECT_FALSE(ComputeStereoDepth(a, a, 600.0, 0.0, {}).ok());
  StereoMatcherOptions even;
  even.block_size_px = 4;
  EXPECT_NE(even.Check().message().find("block_size_px"), std::string::npos);
  StereoMatcherOptions mode;
  mode.mode = "bm";
  EXPECT_FALSE(mode.Check().ok());
  EXPECT_TRUE(StereoMatcherOptions().Check().ok());
}

}  // namespace
}  // namespace roughlabel::geometry
