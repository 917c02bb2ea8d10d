#include "roughlabel/sim/footprint.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace roughlabel::sim {
namespace {

TEST(SimFootprintTest, PointSegmentDistanceHandWorked) {
  const Eigen::Vector2d a(0.0, 0.0), b(4.0, 0.0);
  EXPECT_DOUBLE_EQ(PointSegmentDistance({2.0, 3.0}, a, b), 3.0);   // above the middle
  EXPECT_DOUBLE_EQ(PointSegmentDistance({7.0, 4.0}, a, b), 5.0);   // beyond b: 3-4-5
  EXPECT_DOUBLE_EQ(PointSegmentDistance({-1.0, 0.0}, a, b), 1.0);  // before a, on the line
  EXPECT_DOUBLE_EQ(PointSegmentDistance({1.0, 1.0}, a, a), std::sqrt(2.0));  // degenerate
}

// An L: (0, 0) -> (10, 0) -> (10, 10), sampled every 5 cm like the 200 Hz truth path.
std::vector<Eigen::Vector2d> LPath() {
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i <= 200; ++i) points.emplace_back(0.05 * i, 0.0);
  for (int i = 1; i <= 200; ++i) points.emplace_back(10.0, 0.05 * i);
  return points;
}

TEST(SimFootprintTest, CentrelineDistanceHandWorked) {
  CentrelineDistance centreline(LPath(), 0.5, 20.0);
  EXPECT_NEAR(centreline.Distance(5.0, 3.0), 3.0, 1e-12);                // beside the first leg
  EXPECT_NEAR(centreline.Distance(12.0, 5.0), 2.0, 1e-12);               // beside the second
  EXPECT_NEAR(centreline.Distance(11.0, -1.0), std::sqrt(2.0), 1e-12);   // off the corner
  EXPECT_NEAR(centreline.Distance(5.0, 20.0), std::sqrt(125.0), 1e-12);  // nearest: the end
  EXPECT_NEAR(centreline.Distance(-0.3, -0.4), 0.5, 1e-12);              // before the start
  EXPECT_NEAR(centreline.Distance(7.0, 0.0), 0.0, 1e-12);                // on the path
  CentrelineDistance capped(LPath(), 0.5, 10.0);
  EXPECT_EQ(capped.Distance(5.0, 20.0), std::numeric_limits<double>::infinity());  // 11.2 > 10
  EXPECT_NEAR(capped.Distance(5.0, 9.5), 5.0, 1e-12);  // within the cap: to the second leg
}

TEST(SimFootprintTest, CentrelineDistanceMatchesBruteForce) {
  // A curve (radius 25 m, like the simulator's tightest turns): the cached cells must give the
  // thinned polyline's exact distance everywhere.
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i <= 2000; ++i) {
    const double s = 0.05 * i, a = s / 25.0;
    points.emplace_back(25.0 * std::sin(a), 25.0 * (1.0 - std::cos(a)));
  }
  CentrelineDistance centreline(points, 0.5, 10.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(-10.0, 40.0), y(-10.0, 40.0);
  for (int k = 0; k < 3000; ++k) {
    const double qx = x(rng), qy = y(rng);
    double brute = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i + 1 < points.size(); ++i) {
      brute = std::min(brute, PointSegmentDistance({qx, qy}, points[i], points[i + 1]));
    }
    const double d = centreline.Distance(qx, qy);
    if (brute > 10.0 + 1e-3) {
      EXPECT_EQ(d, std::numeric_limits<double>::infinity());
    } else if (brute < 10.0 - 1e-3) {
      EXPECT_NEAR(d, brute, 1e-3) << qx << " " << qy;  // thinning: a chord's sagitta < 1 mm
    }
  }
}

TEST(SimFootprintTest, FootprintTruthLooksStraightDownHandWorked) {
  // Camera 2 m above flat ground looking straight down: cam x = world x, cam y = -world y,
  // cam z = -world z. Every pixel sees z = 2 m. Centreline: the world y axis.
  const PinholeCamera K{4, 4, 100.0, 100.0, 1.5, 1.5};
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  world_from_cam.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  world_from_cam.translation() = Eigen::Vector3d(0.0, 0.0, 2.0);
  cv::Mat depth(4, 4, CV_32FC1, cv::Scalar(2.0f));
  depth.at<float>(3, 0) = std::numeric_limits<float>::quiet_NaN();  // sky
  std::vector<CentrelineDistance> centreline(2, CentrelineDistance({{0.0, -10.0}, {0.0, 10.0}}));
  const FootprintImages f = FootprintTruth(depth, K, world_from_cam, 2, &centreline);
  // Pixel (u 3, v 3): cam ((3 - 1.5) 2 / 100, 0.03, 2) -> world (0.03, -0.03, 0): 0.03 m from
  // the y axis, stored as round(0.03 * 1024) / 1024 = 31 / 1024.
  EXPECT_FLOAT_EQ(f.distance_m.at<float>(3, 3), 31.0f / 1024.0f);
  EXPECT_FLOAT_EQ(f.range_m.at<float>(3, 3), 2.0f);
  // Pixel (u 1, v 2): x = (1 - 1.5) 0.02 = -0.01 -> 10 / 1024.
  EXPECT_FLOAT_EQ(f.distance_m.at<float>(2, 1), 10.0f / 1024.0f);
  EXPECT_TRUE(std::isnan(f.distance_m.at<float>(3, 0)));  // sky
  EXPECT_TRUE(std::isnan(f.range_m.at<float>(3, 0)));
  EXPECT_TRUE(std::isnan(f.distance_m.at<float>(1, 3)));  // above the label rows
}

}  // namespace
}  // namespace roughlabel::sim
