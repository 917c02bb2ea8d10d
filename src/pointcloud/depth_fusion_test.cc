// Depth fusion (issue 20 part 1) against hand-worked values: a neighbour's point moved by a
// known pose lands on a known pixel with a known depth; the nearest surface is the reference
// where the target has no depth; the gate and the range limit drop what they should; a noisy
// plane seen by several frames is smoother fused than seen once.
#include "roughlabel/pointcloud/depth_fusion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "roughlabel/pointcloud/roughness.h"

namespace roughlabel::pointcloud {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

PinholeCamera SmallCamera(int w = 21, int h = 11, double f = 100.0) {
  PinholeCamera c;
  c.width = w;
  c.height = h;
  c.fx = c.fy = f;
  c.cx = (w - 1) / 2.0;
  c.cy = (h - 1) / 2.0;
  return c;
}

cv::Mat Empty(const PinholeCamera& c) { return cv::Mat(c.height, c.width, CV_32FC1, kNaN); }
cv::Mat All(const PinholeCamera& c) { return cv::Mat(c.height, c.width, CV_8UC1, 255); }

Eigen::Isometry3d Shift(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

TEST(DepthFusion, ANeighboursPointLandsOnTheHandWorkedPixelAndDepth) {
  const PinholeCamera cam = SmallCamera();  // f 100, centre (10, 5)
  cv::Mat view = Empty(cam);
  view.at<float>(5, 10) = 2.0f;  // (0, 0, 2) in the view
  view.at<float>(5, 15) = 2.0f;  // (0.1, 0, 2): moved 1 m back, (0.1, 0, 3) -> u = 13.33 -> 13
  view.at<float>(8, 10) = 2.0f;  // (0, 0.06, 2) -> (0, 0.06, 3) -> v = 7
  DepthFusionOptions o;
  // The view's camera is 1 m in front of the target's (its points are 1 m further away).
  auto fused = FuseDepth(Empty(cam), cam, All(cam), {{view, Shift(0, 0, 1)}}, o);
  ASSERT_TRUE(fused.ok()) << fused.status().message();
  const cv::Mat& d = fused->depth_m;
  EXPECT_FLOAT_EQ(d.at<float>(5, 10), 3.0f);
  EXPECT_FLOAT_EQ(d.at<float>(5, 13), 3.0f);
  EXPECT_FLOAT_EQ(d.at<float>(7, 10), 3.0f);
  EXPECT_TRUE(std::isnan(d.at<float>(5, 15)));  // nothing landed where the view saw it
  EXPECT_EQ(fused->samples, 3);
  EXPECT_EQ(fused->pixels_filled, 3);

  // Turned 90 degrees about the camera's y axis, then 1 m ahead: the view's (0, 0, 2) is the
  // target's (2, 0, 1), u = 100 * 2 / 1 + 10 = 210, outside the 21 px image: not fused.
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  turn.translation() = Eigen::Vector3d(0, 0, 1);
  auto aside = FuseDepth(Empty(cam), cam, All(cam), {{view, turn}}, o);
  ASSERT_TRUE(aside.ok());
  EXPECT_EQ(aside->samples, 0);
}

TEST(DepthFusion, InverseVarianceWeightsTheNearerView) {
  const PinholeCamera cam = SmallCamera();
  DepthFusionOptions o;
  o.sigma_at_1m_m = 0.01;  // sigma 0.04 m at 2 m, 0.16 m at 4 m
  o.gate_sigmas = 100.0;
  cv::Mat target = Empty(cam);
  target.at<float>(5, 10) = 4.2f;  // seen from 4 m: weight 1 / 0.01^2 / 4.2^4
  cv::Mat view = Empty(cam);
  view.at<float>(5, 10) = 2.0f;  // seen from 2 m, 2 m ahead: depth 4.0 in the target
  auto fused = FuseDepth(target, cam, All(cam), {{view, Shift(0, 0, 2)}}, o);
  ASSERT_TRUE(fused.ok());
  const double wt = 1.0 / std::pow(0.01 * 4.2 * 4.2, 2), wv = 1.0 / std::pow(0.01 * 2 * 2, 2);
  EXPECT_NEAR(fused->depth_m.at<float>(5, 10), (wt * 4.2 + wv * 4.0) / (wt + wv), 1e-5);
  EXPECT_EQ(fused->pixels_filled, 0);  // the target had depth there
}

TEST(DepthFusion, GateRangeAndRegionKeepWhatTheyShould) {
  const PinholeCamera cam = SmallCamera();
  DepthFusionOptions o;
  o.sigma_at_1m_m = 0.001;  // at 3 m sigma 0.009 m: the gate is 3 * 0.0127 + 0.05 = 0.088 m
  o.max_range_m = 10.0;
  cv::Mat target = Empty(cam);
  target.at<float>(5, 10) = 3.0f;
  target.at<float>(5, 11) = 3.0f;
  cv::Mat near_view = Empty(cam), far_view = Empty(cam);
  near_view.at<float>(5, 10) = 3.05f;  // within the gate: fused
  near_view.at<float>(5, 11) = 3.5f;   // 0.5 m behind the target's surface: another surface
  // Two samples on a pixel without target depth: the nearest (2.0) is the reference; 2.5 is
  // behind it.
  near_view.at<float>(2, 3) = 2.0f;
  far_view.at<float>(2, 3) = 2.5f;
  far_view.at<float>(5, 12) = 10.5f;  // farther than max_range_m from its camera: unused
  cv::Mat region = All(cam);
  region.at<uint8_t>(8, 8) = 0;
  near_view.at<float>(8, 8) = 3.0f;  // outside the region: unused
  auto fused = FuseDepth(
      target, cam, region,
      {{near_view, Eigen::Isometry3d::Identity()}, {far_view, Eigen::Isometry3d::Identity()}}, o);
  ASSERT_TRUE(fused.ok());
  const cv::Mat& d = fused->depth_m;
  EXPECT_GT(d.at<float>(5, 10), 3.0f);
  EXPECT_LT(d.at<float>(5, 10), 3.05f);
  EXPECT_FLOAT_EQ(d.at<float>(5, 11), 3.0f);
  EXPECT_FLOAT_EQ(d.at<float>(2, 3), 2.0f);
  EXPECT_TRUE(std::isnan(d.at<float>(5, 12)));
  EXPECT_TRUE(std::isnan(d.at<float>(8, 8)));
  EXPECT_EQ(fused->samples, 2);  // (5, 10) and (2, 3)'s nearest
  EXPECT_EQ(fused->pixels_filled, 1);
}

TEST(DepthFusion, ANoisyPlaneSeenByFiveFramesIsSmootherThanSeenOnce) {
  // A wall 6 m ahead, seen by the target and by four frames 1..4 m nearer, each with noise
  // sigma(z) = 0.002 z^2 (0.072 m at 6 m, 0.008 m at 2 m).
  const PinholeCamera cam = SmallCamera(96, 64, 200.0);
  DepthFusionOptions o;
  o.sigma_at_1m_m = 0.002;
  std::mt19937_64 gen(7);
  std::normal_distribution<double> normal;  // the values need not be portable, the ratio is
  auto seen_from = [&](double z) {
    cv::Mat d(cam.height, cam.width, CV_32FC1);
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u)
        d.at<float>(v, u) = static_cast<float>(z + normal(gen) * o.sigma_at_1m_m * z * z);
    return d;
  };
  const cv::Mat target = seen_from(6.0);
  std::vector<DepthView> views;
  for (double ahead : {1.0, 2.0, 3.0, 4.0})
    views.push_back({seen_from(6.0 - ahead), Shift(0, 0, ahead)});
  // The centre, which every view sees.
  cv::Mat region(cam.height, cam.width, CV_8UC1, cv::Scalar(0));
  region(cv::Rect(32, 21, 32, 22)).setTo(255);
  auto fused = FuseDepth(target, cam, region, views, o);
  ASSERT_TRUE(fused.ok());
  RoughnessOptions r;
  r.radius_m = 0.2;
  auto mean_roughness = [&](const cv::Mat& depth) {
    auto rough = ComputeOrganizedRoughness(depth, cam, region, region, r);
    EXPECT_TRUE(rough.ok());
    double sum = 0;
    int n = 0;
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u) {
        const float x = rough->at<float>(v, u);
        if (std::isfinite(x)) sum += x, ++n;
      }
    EXPECT_GT(n, 600);
    return sum / n;
  };
  const double once = mean_roughness(target), fused_mean = mean_roughness(fused->depth_m);
  // Mean |normal noise| is 0.8 sigma: 0.057 m once; fused, mostly the 2 m view's (~0.01 m).
  EXPECT_GT(once, 0.04);
  EXPECT_LT(fused_mean, 0.3 * once);
}

TEST(DepthFusion, AlignmentUndoesAPitchErrorOfTheNeighboursPose) {
  // Flat ground 1.5 m below the camera (y down): z = 1.5 f / (v - cy). The neighbour is the
  // same camera, but its pose says it is pitched by 0.005 rad (one row at f = 200 px): fused as
  // given, each pixel averages its depth with the next row's (0.33 m deeper at 10 m); aligned
  // to the ground normal (0, -1, 0), the pitch is fitted and undone.
  const PinholeCamera cam = SmallCamera(96, 64, 200.0);
  cv::Mat ground = Empty(cam);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u)
      if (v - cam.cy > 4.0) ground.at<float>(v, u) = static_cast<float>(1.5 * 200.0 / (v - cam.cy));
  Eigen::Isometry3d pitched = Eigen::Isometry3d::Identity();
  pitched.linear() = Eigen::AngleAxisd(0.005, Eigen::Vector3d::UnitX()).toRotationMatrix();
  DepthFusionOptions o;
  o.sigma_at_1m_m = 0.002;
  o.ground_normal = Eigen::Vector3d(0, -1, 0);
  o.min_align_samples = 50;  // the 4 px lattice of this small image has ~170
  auto worst_error = [&](bool align) {
    o.align = align;
    auto fused = FuseDepth(ground, cam, All(cam), {{ground, pitched}}, o);
    EXPECT_TRUE(fused.ok());
    EXPECT_EQ(fused->views_aligned, align ? 1 : 0);
    double worst = 0.0;
    for (int v = 48; v < cam.height; ++v)  // z < 20 m (max_range_m)
      for (int u = 0; u < cam.width; ++u) {
        const float f = fused->depth_m.at<float>(v, u), g = ground.at<float>(v, u);
        if (std::isfinite(f)) worst = std::max(worst, std::abs(static_cast<double>(f - g)));
      }
    return worst;
  };
  const double unaligned = worst_error(false), aligned = worst_error(true);
  EXPECT_GT(unaligned, 0.05);
  EXPECT_LT(aligned, 0.1 * unaligned) << "unaligned " << unaligned << " m, aligned " << aligned;
}

TEST(DepthFusion, BadInputsAreRefused) {
  const PinholeCamera cam = SmallCamera();
  DepthFusionOptions o;
  o.sigma_at_1m_m = std::nan("");
  EXPECT_FALSE(o.Check().ok());
  o = DepthFusionOptions();
  o.max_range_m = 0.0;
  EXPECT_FALSE(o.Check().ok());
  o = DepthFusionOptions();
  EXPECT_FALSE(FuseDepth(cv::Mat(3, 3, CV_32FC1), cam, All(cam), {}, o).ok());
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = std::nan("");
  const auto r = FuseDepth(Empty(cam), cam, All(cam), {{Empty(cam), bad}}, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("non-finite pose"), std::string::npos);
}

}  // namespace
}  // namespace roughlabel::pointcloud
