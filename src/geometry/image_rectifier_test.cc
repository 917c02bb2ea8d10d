#include "roughlabel/geometry/image_rectifier.h"

#include <gtest/gtest.h>

#include <cmath>

namespace roughlabel::geometry {
namespace {

Eigen::Matrix3d K(double f, double cx, double cy) {
  Eigen::Matrix3d k;
  k << f, 0, cx, 0, f, cy, 0, 0, 1;
  return k;
}

TEST(ImageRectifierTest, RawPixelFollowsTheLens) {
  LensDistortion lens;
  lens.model = DistortionModel::kRadTan;
  lens.coeffs = {0.1, 0, 0, 0};
  const PinholeCamera rect{64, 48, 100.0, 100.0, 31.5, 23.5};
  auto r = ImageRectifier::Create(K(100, 31.5, 23.5), lens, 64, 48, rect);
  ASSERT_TRUE(r.ok()) << r.status().message();
  // u = 31.5 + 50: x = 0.5, x_d = 0.5125 (lens_distortion_test) -> u_raw = 31.5 + 51.25.
  const Eigen::Vector2d raw = r->RawPixel(81.5, 23.5);
  EXPECT_NEAR(raw.x(), 82.75, 1e-12);
  EXPECT_NEAR(raw.y(), 23.5, 1e-12);
  EXPECT_EQ(r->RawPixel(31.5, 23.5), Eigen::Vector2d(31.5, 23.5));
  // A strong pincushion lens (k1 = 0.5: the corner's x_d is 1.08 x) samples the rectified
  // corners from outside the raw image.
  lens.coeffs = {0.5, 0, 0, 0};
  auto pincushion = ImageRectifier::Create(K(100, 31.5, 23.5), lens, 64, 48, rect);
  ASSERT_TRUE(pincushion.ok());
  EXPECT_LT(pincushion->covered_fraction(), 1.0);
  EXPECT_GT(pincushion->covered_fraction(), 0.8);
}

TEST(ImageRectifierTest, IdentityLensReturnsTheImage) {
  const PinholeCamera cam{40, 30, 50.0, 50.0, 19.5, 14.5};
  auto r = ImageRectifier::Create(K(50, 19.5, 14.5), LensDistortion{}, 40, 30, cam);
  ASSERT_TRUE(r.ok());
  cv::Mat image(30, 40, CV_8UC3);
  cv::randu(image, 0, 255);
  const cv::Mat out = r->RectifyImage(image);
  EXPECT_EQ(cv::norm(out, image, cv::NORM_INF), 0.0);
  cv::Mat depth(30, 40, CV_32FC1);
  cv::randu(depth, 1.0, 10.0);
  EXPECT_EQ(cv::norm(r->RectifyDepth(depth), depth, cv::NORM_INF), 0.0);
  EXPECT_DOUBLE_EQ(r->covered_fraction(), 1.0);
  // Another size is passed through for the caller to report.
  const cv::Mat other(10, 10, CV_32FC1, cv::Scalar(2));
  EXPECT_EQ(r->RectifyDepth(other).data, other.data);
}

// A raw image painted as a function of the undistorted pixel it shows comes back, after
// rectification, as that function of the rectified pixel.
TEST(ImageRectifierTest, UndoesABarrelLens) {
  LensDistortion lens;
  lens.model = DistortionModel::kRadTan;
  lens.coeffs = {-0.25, 0.05, 0.001, -0.0005};
  const int W = 160, H = 120;
  const PinholeCamera cam{W, H, 120.0, 120.0, 79.5, 59.5};
  const Eigen::Matrix3d k = K(120, 79.5, 59.5);
  // Raw pixel (u, v) sees the undistorted normalized point Undistort(K^-1 (u, v)).
  cv::Mat raw(H, W, CV_32FC1), raw_depth(H, W, CV_32FC1);
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const Eigen::Vector2d x = Undistort(lens, {(u - 79.5) / 120.0, (v - 59.5) / 120.0});
      raw.at<float>(v, u) = static_cast<float>(100.0 + 50.0 * x.x() + 30.0 * x.y());  // smooth
      raw_depth.at<float>(v, u) = static_cast<float>(5.0 + x.x());
    }
  }
  auto r = ImageRectifier::Create(k, lens, W, H, cam);
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r->covered_fraction(), 1.0);  // barrel: the rectified view is inside
  const cv::Mat rect = r->RectifyImage(raw), rect_depth = r->RectifyDepth(raw_depth);
  double worst = 0.0, worst_depth = 0.0;
  for (int v = 2; v < H - 2; ++v) {
    for (int u = 2; u < W - 2; ++u) {
      const double x = (u - 79.5) / 120.0, y = (v - 59.5) / 120.0;
      worst = std::max(worst, std::fabs(rect.at<float>(v, u) - (100.0 + 50.0 * x + 30.0 * y)));
      worst_depth = std::max(worst_depth, std::fabs(rect_depth.at<float>(v, u) - (5.0 + x)));
    }
  }
  // Bilinear on a function with gradient <= 0.6 per raw pixel: error from the 1/32-px
  // fixed-point maps and the curvature, well under 0.05. Nearest depth: half a raw pixel of
  // a 1/120-per-pixel slope, scaled by the lens (<= 1.6x here).
  EXPECT_LT(worst, 0.05);
  EXPECT_LT(worst_depth, 0.8 / 120.0);
}

TEST(ImageRectifierTest, RefusesBadInputs) {
  const PinholeCamera cam{40, 30, 50.0, 50.0, 19.5, 14.5};
  LensDistortion bad;
  bad.model = DistortionModel::kEquidistant;
  bad.coeffs = {0.1};
  EXPECT_FALSE(ImageRectifier::Create(K(50, 19.5, 14.5), bad, 40, 30, cam).ok());
  EXPECT_FALSE(ImageRectifier::Create(K(0, 19.5, 14.5), LensDistortion{}, 40, 30, cam).ok());
  EXPECT_FALSE(ImageRectifier::Create(K(50, 19.5, 14.5), LensDistortion{}, 0, 30, cam).ok());
}

}  // namespace
}  // namespace roughlabel::geometry
