#include "roughlabel/trajectory/dead_reckoning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace roughlabel::trajectory {
namespace {

std::vector<double> Stamps(int n, double dt, double t0 = 0.0) {
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = t0 + i * dt;
  return t;
}

TEST(DeadReckoning, StraightLine) {
  const auto t = Stamps(201, 0.005);
  const auto path = DeadReckon(t, std::vector<double>(201, 2.0), std::vector<double>(201, 0.0));
  ASSERT_TRUE(path.ok());
  ASSERT_EQ(path->size(), 201u);
  EXPECT_DOUBLE_EQ(path->front().x_m, 0.0);
  EXPECT_NEAR(path->back().x_m, 2.0, 1e-12);
  EXPECT_EQ(path->back().y_m, 0.0);
  EXPECT_EQ(path->back().theta_rad, 0.0);
  EXPECT_DOUBLE_EQ(path->back().t_s, 1.0);
}

TEST(DeadReckoning, ConstantRateCircleClosedForm) {
  // With constant v and w, each step of eq. 4.1 is a chord of length v dt at the chord's
  // heading, so the points lie exactly on a circle of radius R' = v dt / (2 sin(w dt / 2)):
  // after n steps theta = n w dt, x = R' sin(theta), y = R' (1 - cos(theta)).
  const double v = 5.0, w = 0.4, dt = 0.005;
  const int n = 2000;
  const auto path =
      DeadReckon(Stamps(n + 1, dt), std::vector<double>(n + 1, v), std::vector<double>(n + 1, w));
  ASSERT_TRUE(path.ok());
  const double r = v * dt / (2.0 * std::sin(w * dt / 2.0));
  for (int i : {1, 10, 500, 1234, n}) {
    const double theta = i * w * dt;
    EXPECT_NEAR((*path)[i].theta_rad, theta, 1e-12);
    EXPECT_NEAR((*path)[i].x_m, r * std::sin(theta), 1e-9) << i;
    EXPECT_NEAR((*path)[i].y_m, r * (1.0 - std::cos(theta)), 1e-9) << i;
  }
  // And R' is the true radius v / w to second order.
  EXPECT_NEAR(r, v / w, 1e-5);
}

TEST(DeadReckoning, IrregularStepsUseEachStepsOwnDt) {
  const auto path = DeadReckon({0.0, 0.5, 1.5}, {2.0, 1.0, 0.0}, {1.0, 0.5, 0.0});
  ASSERT_TRUE(path.ok());
  // Step 0: dt 0.5, theta 0.25 then 0.5; step 1: dt 1, theta 0.75 then 1.0.
  EXPECT_NEAR((*path)[1].x_m, 2.0 * std::cos(0.25) * 0.5, 1e-12);
  EXPECT_NEAR((*path)[2].x_m, std::cos(0.25) + std::cos(0.75), 1e-12);
  EXPECT_NEAR((*path)[2].y_m, std::sin(0.25) + std::sin(0.75), 1e-12);
  EXPECT_NEAR((*path)[2].theta_rad, 1.0, 1e-12);
}

TEST(DeadReckoning, BadInputsAreErrors) {
  EXPECT_FALSE(DeadReckon({0, 1}, {1}, {0, 0}).ok());
  const auto backwards = DeadReckon({0, 1, 0.5}, {1, 1, 1}, {0, 0, 0});
  ASSERT_FALSE(backwards.ok());
  EXPECT_NE(backwards.status().message().find("sample 1"), std::string::npos);
  EXPECT_TRUE(DeadReckon({}, {}, {}).value().empty());
}

TEST(DeadReckoning, SpeedInterpolationHoldsAtTheEnds) {
  std::vector<SpeedSample> odom = {{0.0, 0.0, 0.1}, {1.0, 2.0, 0.3}, {2.0, 2.0, 0.3}};
  const auto v = InterpolateSpeed(odom, {-1.0, 0.25, 1.5, 3.0});
  EXPECT_DOUBLE_EQ(v[0], 0.0);
  EXPECT_DOUBLE_EQ(v[1], 0.5);
  EXPECT_DOUBLE_EQ(v[2], 2.0);
  EXPECT_DOUBLE_EQ(v[3], 2.0);
  const auto w = InterpolateYawRate(odom, {0.5});
  EXPECT_DOUBLE_EQ(w[0], 0.2);
  // Unsorted queries still work.
  const auto back = InterpolateSpeed(odom, {1.5, 0.5});
  EXPECT_DOUBLE_EQ(back[0], 2.0);
  EXPECT_DOUBLE_EQ(back[1], 1.0);
}

TEST(DeadReckoning, ResampleTrajectoryUnwrapsAndDropsOutside) {
  Path traj = {{0.0, 0.0, 0.0, 3.1}, {1.0, 2.0, -1.0, -3.1}};
  int first = -2;
  const auto p = ResampleTrajectory(traj, {-0.5, 0.0, 0.5, 1.0, 1.5}, &first);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(first, 1);
  ASSERT_EQ(p->size(), 3u);
  EXPECT_DOUBLE_EQ((*p)[1].x_m, 1.0);
  EXPECT_DOUBLE_EQ((*p)[1].y_m, -0.5);
  EXPECT_NEAR((*p)[1].theta_rad, M_PI, 1e-12);  // through pi, not through 0
  EXPECT_FALSE(ResampleTrajectory({traj[0]}, {0.0}, &first).ok());
  EXPECT_FALSE(ResampleTrajectory({traj[0], traj[0]}, {0.0}, &first).ok());
}

TEST(Sync, StartIndexByStampWithOffset) {
  Path path;
  for (double t : Stamps(200, 0.005, 10.0)) path.push_back({t, 0, 0, 0});
  SyncOptions o;
  o.time_offset_s = 0.01;
  // t = 10.0123 + 0.01 = 10.0223 -> first stamp >= is 10.025, index 5.
  EXPECT_EQ(StartIndex(path, 0, 10.0123, o), 5);
  EXPECT_EQ(StartIndex(path, 0, 10.015 - 0.01, o), 3);  // exactly on a stamp
  o.time_offset_s = 0.0;
  EXPECT_EQ(StartIndex(path, 0, 9.95, o), 0);   // 0.05 s before the first: still near
  EXPECT_EQ(StartIndex(path, 0, 9.8, o), -1);   // 0.2 s before the first: no IMU
  EXPECT_EQ(StartIndex(path, 0, 11.5, o), -1);  // after the last
}

TEST(Sync, StartIndexInsideAGapIsNone) {
  Path path = {{0.0, 0, 0, 0}, {0.005, 0, 0, 0}, {2.0, 0, 0, 0}};
  SyncOptions o;
  EXPECT_EQ(StartIndex(path, 0, 1.0, o), -1);
  EXPECT_EQ(StartIndex(path, 0, 1.95, o), 2);
}

TEST(Sync, ThesisIndexSync) {
  Path path(1000);
  SyncOptions o;
  o.mode = SyncMode::kIndex;
  EXPECT_EQ(StartIndex(path, 3, 123.0, o), 60);  // eq. 4.2-4.3: 3 / 10 Hz * 200 Hz
  EXPECT_EQ(StartIndex(path, 49, 0.0, o), 980);
  EXPECT_EQ(StartIndex(path, 50, 0.0, o), -1);
  EXPECT_FALSE(ParseSyncMode("nearest").ok());
}

TEST(DeadReckoning, ANonFiniteInputIsHeldNotCarried) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // t = 0, 1, 2, 3, 4; v = 1, NaN, 1, inf, 1 (held at 1); w = 0, NaN at 2 (held at 0).
  const auto path = DeadReckon({0, 1, 2, 3, 4}, {1, nan, 1, INFINITY, 1}, {0, 0, nan, 0, 0});
  ASSERT_TRUE(path.ok());
  for (int i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ((*path)[i].x_m, i);
    EXPECT_DOUBLE_EQ((*path)[i].y_m, 0.0);
    EXPECT_DOUBLE_EQ((*path)[i].theta_rad, 0.0);
  }
  // A rate of 0.5 rad/s held across a NaN: theta = 0.5 per second throughout.
  const auto turn = DeadReckon({0, 1, 2, 3}, {0, 0, 0, 0}, {0.5, nan, 0.5, 0.5});
  ASSERT_TRUE(turn.ok());
  EXPECT_DOUBLE_EQ((*turn)[3].theta_rad, 1.5);
  // Before the first finite speed: 0.
  const auto start = DeadReckon({0, 1, 2}, {nan, 2, 2}, {0, 0, 0});
  ASSERT_TRUE(start.ok());
  EXPECT_DOUBLE_EQ((*start)[1].x_m, 0.0);
  EXPECT_DOUBLE_EQ((*start)[2].x_m, 2.0);
  // A non-finite stamp is an error, not a NaN path.
  const auto bad = DeadReckon({0, nan, 2}, {1, 1, 1}, {0, 0, 0});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("not finite"), std::string::npos);
}

}  // namespace
}  // namespace roughlabel::trajectory
