// Affine patch alignment against images rendered from an analytic texture under a known warp.
#include "roughlabel/calibration/affine_patch.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <opencv2/video/tracking.hpp>

namespace roughlabel::calibration {
namespace {

// A smooth texture (wavelengths 11-27 px), so bilinear sampling is nearly exact.
double Texture(double x, double y) {
  return 128.0 + 40.0 * std::sin(0.31 * x + 0.17 * y) +
         35.0 * std::sin(-0.23 * x + 0.41 * y + 1.0) + 25.0 * std::sin(0.53 * x - 0.29 * y + 2.0);
}

// image(x) = Texture(W^-1 x) + offset, with W(x) = A (x - c) + c + t: the texture's point x
// appears at W(x).
cv::Mat Render(const Eigen::Matrix2d& a, const Eigen::Vector2d& t, const Eigen::Vector2d& c,
               double offset) {
  cv::Mat image(120, 160, CV_32FC1);
  const Eigen::Matrix2d a_inv = a.inverse();
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const Eigen::Vector2d x = a_inv * (Eigen::Vector2d(u, v) - c - t) + c;
      image.at<float>(v, u) = static_cast<float>(Texture(x.x(), x.y()) + offset);
    }
  }
  return image;
}

TEST(AffinePatchTest, BilinearSampleIsExactOnAPlaneAndFailsOutside) {
  cv::Mat image(4, 5, CV_32FC1);
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 5; ++u) image.at<float>(v, u) = static_cast<float>(2 * u + 3 * v);
  float value = 0;
  ASSERT_TRUE(SampleBilinear(image, 1.25, 2.5, &value));
  EXPECT_NEAR(value, 2 * 1.25 + 3 * 2.5, 1e-5);
  ASSERT_TRUE(SampleBilinear(image, 4.0, 3.0, &value));  // the last pixel itself
  EXPECT_NEAR(value, 17.0, 1e-5);
  EXPECT_FALSE(SampleBilinear(image, 4.01, 1.0, &value));
  EXPECT_FALSE(SampleBilinear(image, -0.01, 1.0, &value));
}

TEST(AffinePatchTest, RecoversAnExpandingShearedPatchWhereTranslationOnlyKltIsBiased) {
  const Eigen::Vector2d c(80, 60);  // the feature, at an integer pixel as detected
  Eigen::Matrix2d a;
  a << 1.12, 0.06, -0.03, 1.08;  // the ground patch expands by ~10 % and shears
  const Eigen::Vector2d t(2.3, -1.7);
  const cv::Mat first = Render(Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero(), c, 0.0);
  const cv::Mat later = Render(a, t, c, 15.0);  // and the exposure brightens by 15 levels
  AffinePatch patch;
  ASSERT_TRUE(patch.Reset(first, c, AffinePatchOptions()));
  ASSERT_TRUE(patch.Align(later, c + t + Eigen::Vector2d(0.6, -0.5)));  // a KLT-like start
  EXPECT_LT((patch.center() - (c + t)).norm(), 0.03);
  EXPECT_LT((patch.warp().linear - a).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_GT(patch.last_ncc(), 0.999);
  EXPECT_FALSE(patch.NeedsNewTemplate());

  // The same feature with OpenCV's translation-only pyramidal KLT (8-bit images as in the
  // tracker): the expansion about a point whose window texture is not symmetric pulls it off.
  cv::Mat first8, later8;
  first.convertTo(first8, CV_8U);
  later.convertTo(later8, CV_8U);
  std::vector<cv::Point2f> p0 = {cv::Point2f(c.x(), c.y())}, p1;
  std::vector<uchar> status;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(
      first8, later8, p0, p1, status, err, cv::Size(15, 15), 3,
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 0.001));
  ASSERT_TRUE(status[0]);
  const double klt_error = (Eigen::Vector2d(p1[0].x, p1[0].y) - (c + t)).norm();
  EXPECT_GT(klt_error, 0.05) << "translation-only KLT unexpectedly unbiased here";
}

TEST(AffinePatchTest, AFailedAlignmentLeavesTheWarpAlone) {
  const Eigen::Vector2d c(80, 60);
  const cv::Mat first = Render(Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero(), c, 0.0);
  AffinePatch patch;
  ASSERT_TRUE(patch.Reset(first, c, AffinePatchOptions()));
  cv::Mat other(first.size(), CV_32FC1);  // a different texture: low correlation
  for (int v = 0; v < other.rows; ++v)
    for (int u = 0; u < other.cols; ++u)
      other.at<float>(v, u) = static_cast<float>(128 + 60 * std::sin(0.9 * u) * std::cos(0.7 * v));
  EXPECT_FALSE(patch.Align(other, c));
  EXPECT_EQ(patch.center(), c);
  EXPECT_FALSE(patch.Align(first, Eigen::Vector2d(2, 2)));  // the window leaves the image
  EXPECT_EQ(patch.center(), c);
}

TEST(AffinePatchTest, RefusesTexturelessTemplatesAndAsksForANewOneWhenScaledFar) {
  const cv::Mat flat(60, 60, CV_32FC1, cv::Scalar(90.0f));
  AffinePatch patch;
  EXPECT_FALSE(patch.Reset(flat, Eigen::Vector2d(30, 30), AffinePatchOptions()));
  EXPECT_FALSE(patch.valid());
  const Eigen::Vector2d c(80, 60);
  const cv::Mat first = Render(Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero(), c, 0.0);
  EXPECT_FALSE(patch.Reset(first, Eigen::Vector2d(3, 3), AffinePatchOptions()));  // off image
  ASSERT_TRUE(patch.Reset(first, c, AffinePatchOptions()));
  const cv::Mat zoomed = Render(1.5 * Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero(), c, 0);
  ASSERT_TRUE(patch.Align(zoomed, c));
  EXPECT_NEAR(patch.warp().linear(0, 0), 1.5, 5e-3);
  EXPECT_TRUE(patch.NeedsNewTemplate());
}

TEST(AffinePatchOptionsTest, CheckNamesTheBadField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(AffinePatchOptions().Check().ok());
  AffinePatchOptions o;
  o.radius_px = 31;
  EXPECT_EQ(o.Check().message(), "`radius_px` must be in 2..30 (got 31)");
  o = AffinePatchOptions();
  o.max_iterations = 0;
  EXPECT_FALSE(o.Check().ok());
  o = AffinePatchOptions();
  o.epsilon_px = nan;
  EXPECT_EQ(o.Check().message(), "`epsilon_px` must be in (0, 100] (got nan)");
  o = AffinePatchOptions();
  o.min_ncc = 1.5;
  EXPECT_FALSE(o.Check().ok());
  o.min_ncc = nan;
  EXPECT_FALSE(o.Check().ok());
  o = AffinePatchOptions();
  o.max_scale = 1.0;
  EXPECT_EQ(o.Check().message(), "`max_scale` must be in (1, 100] (got 1)");
  o.max_scale = nan;
  EXPECT_FALSE(o.Check().ok());
}

}  // namespace
}  // namespace roughlabel::calibration
