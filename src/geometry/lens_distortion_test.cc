#include "roughlabel/geometry/lens_distortion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>

namespace roughlabel::geometry {
namespace {

LensDistortion Lens(DistortionModel model, std::vector<double> coeffs) {
  LensDistortion lens;
  lens.model = model;
  lens.coeffs = std::move(coeffs);
  return lens;
}

TEST(LensDistortionTest, HandWorkedValues) {
  // radtan, k1 = 0.1: x = (0.5, 0), r² = 0.25, s = 1.025 -> x_d = (0.5125, 0).
  Eigen::Vector2d d = Distort(Lens(DistortionModel::kRadTan, {0.1, 0, 0, 0}), {0.5, 0.0});
  EXPECT_NEAR(d.x(), 0.5125, 1e-15);
  EXPECT_NEAR(d.y(), 0.0, 1e-15);
  // radtan, p1 = 0.01: x = (0.2, 0.3), r² = 0.13: x_d = 0.2 + 2 p1 x y = 0.2012,
  // y_d = 0.3 + p1 (r² + 2 y²) = 0.3 + 0.01 (0.13 + 0.18) = 0.3031.
  d = Distort(Lens(DistortionModel::kRadTan, {0, 0, 0.01, 0}), {0.2, 0.3});
  EXPECT_NEAR(d.x(), 0.2012, 1e-15);
  EXPECT_NEAR(d.y(), 0.3031, 1e-15);
  // equidistant, k1 = 0.1: x = (1, 0), θ = π/4, θ_d = θ (1 + 0.1 θ²) = 0.7853982 · 1.0616850 =
  // 0.8338455
  d = Distort(Lens(DistortionModel::kEquidistant, {0.1, 0, 0, 0}), {1.0, 0.0});
  const double t = M_PI / 4;
  EXPECT_NEAR(d.x(), t * (1 + 0.1 * t * t), 1e-15);
  EXPECT_NEAR(d.x(), 0.8338455, 1e-7);
  // rational: k4 = 1 divides by 1 + r²: x = (1, 0) -> 0.5.
  d = Distort(Lens(DistortionModel::kRationalPolynomial, {0, 0, 0, 0, 0, 1, 0, 0}), {1.0, 0.0});
  EXPECT_NEAR(d.x(), 0.5, 1e-15);
  // The image centre never moves.
  EXPECT_EQ(Distort(Lens(DistortionModel::kEquidistant, {0.3, 0.1, 0, 0}), {0, 0}),
            Eigen::Vector2d(0, 0));
}

TEST(LensDistortionTest, AgreesWithOpenCv) {
  const std::vector<double> radtan = {-0.28, 0.07, 0.0012, -0.0009, 0.01};
  const std::vector<double> rational = {-0.28, 0.07, 0.0012, -0.0009, 0.01, 0.02, -0.01, 0.003};
  const std::vector<double> fisheye = {-0.01, 0.02, -0.005, 0.001};
  std::vector<cv::Point3d> points;
  for (double x = -0.8; x <= 0.8; x += 0.2) {
    for (double y = -0.5; y <= 0.5; y += 0.25) points.emplace_back(x, y, 1.0);
  }
  const cv::Mat K = cv::Mat::eye(3, 3, CV_64F), zero = cv::Mat::zeros(3, 1, CV_64F);
  std::vector<cv::Point2d> cv_radtan, cv_rational, cv_fisheye;
  cv::projectPoints(points, zero, zero, K, radtan, cv_radtan);
  cv::projectPoints(points, zero, zero, K, rational, cv_rational);
  cv::fisheye::projectPoints(points, cv_fisheye, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                             cv::Matx33d::eye(), cv::Vec4d(fisheye.data()));
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d x(points[i].x, points[i].y);
    const Eigen::Vector2d a = Distort(Lens(DistortionModel::kRadTan, radtan), x);
    const Eigen::Vector2d b = Distort(Lens(DistortionModel::kRationalPolynomial, rational), x);
    const Eigen::Vector2d c = Distort(Lens(DistortionModel::kEquidistant, fisheye), x);
    EXPECT_NEAR(a.x(), cv_radtan[i].x, 1e-12) << i;
    EXPECT_NEAR(a.y(), cv_radtan[i].y, 1e-12) << i;
    EXPECT_NEAR(b.x(), cv_rational[i].x, 1e-12) << i;
    EXPECT_NEAR(b.y(), cv_rational[i].y, 1e-12) << i;
    EXPECT_NEAR(c.x(), cv_fisheye[i].x, 1e-12) << i;
    EXPECT_NEAR(c.y(), cv_fisheye[i].y, 1e-12) << i;
  }
}

TEST(LensDistortionTest, UndistortInvertsDistort) {
  for (const LensDistortion& lens :
       {Lens(DistortionModel::kRadTan, {-0.28, 0.07, 0.0012, -0.0009, 0.01}),
        Lens(DistortionModel::kEquidistant, {-0.01, 0.02, -0.005, 0.001}),
        Lens(DistortionModel::kNone, {})}) {
    for (double x = -0.8; x <= 0.8; x += 0.1) {
      for (double y = -0.5; y <= 0.5; y += 0.1) {
        bool converged = false;
        const Eigen::Vector2d back = Undistort(lens, Distort(lens, {x, y}), &converged);
        EXPECT_TRUE(converged);
        EXPECT_NEAR(back.x(), x, 1e-10);
        EXPECT_NEAR(back.y(), y, 1e-10);
      }
    }
  }
}

TEST(LensDistortionTest, ParsesNamesAndChecksCoefficients) {
  EXPECT_EQ(*ParseDistortionModel("plumb_bob"), DistortionModel::kRadTan);
  EXPECT_EQ(*ParseDistortionModel("radtan"), DistortionModel::kRadTan);
  EXPECT_EQ(*ParseDistortionModel("fisheye"), DistortionModel::kEquidistant);
  EXPECT_EQ(*ParseDistortionModel(""), DistortionModel::kNone);
  const auto bad = ParseDistortionModel("kannala");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("plumb_bob"), std::string::npos);
  EXPECT_TRUE(Lens(DistortionModel::kRadTan, {0, 0, 0, 0}).Check().ok());
  EXPECT_TRUE(Lens(DistortionModel::kRadTan, {0, 0, 0, 0, 0}).Check().ok());
  EXPECT_FALSE(Lens(DistortionModel::kRadTan, {0, 0, 0}).Check().ok());
  EXPECT_FALSE(Lens(DistortionModel::kEquidistant, {0, 0, 0, 0, 0}).Check().ok());
  EXPECT_FALSE(Lens(DistortionModel::kRadTan, {NAN, 0, 0, 0}).Check().ok());
  EXPECT_TRUE(Lens(DistortionModel::kRadTan, {0, 0, 0, 0}).IsIdentity());
  EXPECT_FALSE(Lens(DistortionModel::kRadTan, {0.1, 0, 0, 0}).IsIdentity());
}

}  // namespace
}  // namespace roughlabel::geometry
