#include "roughlabel/labeling/path_projection.h"

#include <gtest/gtest.h>

#include <cmath>

#include "roughlabel/core/rig.h"
#include "test_camera.h"

namespace roughlabel::labeling {
namespace {

using testing::ForwardCamera;
using testing::kCamera;

TEST(PathProjection, GroundPointInTheStartPosesFrame) {
  // Start pose at (1, 1) facing +y; a point at (1, 11) is 10 m straight ahead.
  Path path = {{0.0, 1.0, 1.0, M_PI / 2}, {1.0, 1.0, 11.0, M_PI / 2}, {2.0, 0.0, 11.0, 0.0}};
  const Eigen::Vector3d a = GroundPointInRobotFrame(path, 0, 1, 2.0);
  EXPECT_NEAR(a.x(), 10.0, 1e-12);
  EXPECT_NEAR(a.y(), 0.0, 1e-12);
  EXPECT_EQ(a.z(), -2.0);
  const Eigen::Vector3d b = GroundPointInRobotFrame(path, 0, 2, 2.0);  // 1 m to the right
  EXPECT_NEAR(b.x(), 10.0, 1e-12);
  EXPECT_NEAR(b.y(), 1.0, 1e-12);  // x decreased -> to the left when facing +y
}

TEST(PathProjection, LateralGroundPointFollowsTheHeadingAtThatSample) {
  // Start at the origin facing +x; sample 1 at (5, 0) facing +y: its left is -x.
  Path path = {{0.0, 0.0, 0.0, 0.0}, {1.0, 5.0, 0.0, M_PI / 2}};
  const Eigen::Vector3d left = LateralGroundPointInRobotFrame(path, 0, 1, 2.0, 0.7);
  EXPECT_NEAR(left.x(), 4.3, 1e-12);
  EXPECT_NEAR(left.y(), 0.0, 1e-12);
  EXPECT_EQ(left.z(), -2.0);
  const Eigen::Vector3d start_left = LateralGroundPointInRobotFrame(path, 0, 0, 2.0, 0.7);
  EXPECT_NEAR(start_left.y(), 0.7, 1e-12);
}

TEST(PathProjection, TrackEdgesGiveTheMetricHalfWidth) {
  // Straight ahead, edges +-0.7 m at x m ahead: u = 512 -+ 500 * 0.7 / x, half-width 350 / x.
  Path path;
  for (int j = 0; j <= 100; ++j) path.push_back({j * 0.1, j * 0.5, 0.0, 0.0});
  // A last sample turned 90 deg: its track is seen lengthwise, both edges on u = 512.
  path.push_back({10.1, 50.0, 0.0, M_PI / 2});
  ProjectionOptions o;
  const auto thesis = ProjectPath(path, 0, ForwardCamera(), kCamera, o);
  EXPECT_TRUE(std::isnan(thesis.front().half_width_px));
  o.track_half_width_m = 0.7;
  const auto pts = ProjectPath(path, 0, ForwardCamera(), kCamera, o);
  ASSERT_EQ(pts.size(), thesis.size());
  EXPECT_NEAR(pts.front().half_width_px, 350.0 / 4.0, 1e-9);  // x = 4 m
  EXPECT_NEAR(pts[12].half_width_px, 350.0 / 10.0, 1e-9);     // j = 20, x = 10 m
  EXPECT_NEAR(pts.back().half_width_px, 0.0, 1e-9);
  // An edge behind the camera: the other edge's offset from the centre.
  Path beside = {{0.0, 0.0, 0.0, 0.0}, {1.0, 4.0, 0.0, M_PI / 2}};
  o.track_half_width_m = 4.5;  // the left edge at x = -0.5 m
  const auto one = ProjectPath(beside, 0, ForwardCamera(), kCamera, o);
  ASSERT_EQ(one.size(), 1u);
  // The right edge at x = 8.5 m, y = 0: u = 512 = the centre's u.
  EXPECT_NEAR(one.front().half_width_px, 0.0, 1e-9);
}

TEST(PathProjection, StraightPathEntersAtTheBottomAndRisesToTheHorizon) {
  Path path;
  for (int j = 0; j <= 100; ++j) path.push_back({j * 0.1, j * 0.5, 0.0, 0.0});
  ProjectionOptions o;
  const auto pts = ProjectPath(path, 0, ForwardCamera(), kCamera, o);
  // v = 272 + 1000 / x < 543.5 for x > 3.683: the first kept point is x = 4.0 (j = 8).
  ASSERT_FALSE(pts.empty());
  EXPECT_EQ(pts.front().path_index, 8);
  EXPECT_NEAR(pts.front().v, 272 + 1000.0 / 4.0, 1e-9);
  EXPECT_NEAR(pts.front().u, 512.0, 1e-9);
  EXPECT_EQ(pts.back().path_index, 100);
  EXPECT_EQ(pts.size(), 93u);
  // From a later start the same ground points are nearer.
  const auto later = ProjectPath(path, 10, ForwardCamera(), kCamera, o);
  ASSERT_FALSE(later.empty());
  EXPECT_EQ(later.front().path_index, 18);
}

TEST(PathProjection, FirstExitStopsWhereTheThesisKeepsGoing) {
  Path path;
  for (int j = 0; j <= 40; ++j) {
    const double y = (j >= 21 && j < 30) ? 100.0 : 0.0;  // leaves sideways, comes back
    path.push_back({j * 0.1, j * 0.5, y, 0.0});
  }
  ProjectionOptions o;
  const auto first_exit = ProjectPath(path, 0, ForwardCamera(), kCamera, o);
  ASSERT_FALSE(first_exit.empty());
  EXPECT_EQ(first_exit.back().path_index, 20);
  o.clip = PathClip::kThesis;
  const auto thesis = ProjectPath(path, 0, ForwardCamera(), kCamera, o);
  EXPECT_EQ(thesis.back().path_index, 40);
  EXPECT_EQ(thesis.size(), first_exit.size() + 11);  // j = 30..40
}

TEST(PathProjection, LookaheadAndBadStart) {
  Path path;
  for (int j = 0; j <= 100; ++j) path.push_back({j * 0.1, j * 0.5, 0.0, 0.0});
  ProjectionOptions o;
  o.max_lookahead_s = 2.0;  // j <= 20
  const auto pts = ProjectPath(path, 0, ForwardCamera(), kCamera, o);
  ASSERT_FALSE(pts.empty());
  EXPECT_EQ(pts.back().path_index, 20);
  EXPECT_TRUE(ProjectPath(path, -1, ForwardCamera(), kCamera, o).empty());
  EXPECT_TRUE(ProjectPath(path, 101, ForwardCamera(), kCamera, o).empty());
  EXPECT_FALSE(ParsePathClip("last").ok());
}

}  // namespace
}  // namespace roughlabel::labeling
