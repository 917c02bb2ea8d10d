// The within-interval motion model (motion_model.h) on hand-worked values, and its users
// agreeing with one another.
#include "roughlabel/calibration/motion_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "roughlabel/calibration/cost_functions.h"

namespace roughlabel::calibration {
namespace {

// 2 m/s straight along the dead-reckoning x axis (no turn): the table's pose at t is (2t, 0, 0).
std::vector<MotionSample> Straight() {
  std::vector<MotionSample> m;
  for (int i = 0; i <= 200; ++i) m.push_back({i * 0.01, 2.0, 0.0});
  return m;
}

TEST(MotionModelTest, CorrectIncrementScalesAndTurnsTheChordByHalfTheBias) {
  // dθ' = dθ - b dt = 0.1 - 0.01 * 2 = 0.08; the chord (1, 0) turned by -b dt / 2 = -0.01 and
  // stretched by 1.1: (1.1 cos 0.01, -1.1 sin 0.01).
  const double motion[2] = {1.1, 0.01};
  const PlanarIncrement<double> inc = CorrectIncrement(1.0, 0.0, 0.1, 2.0, motion);
  EXPECT_NEAR(inc.dx_m, 1.1 * 0.9999500004166653, 1e-15);
  EXPECT_NEAR(inc.dy_m, -1.1 * 0.009999833334166664, 1e-15);
  EXPECT_NEAR(inc.dtheta_rad, 0.08, 1e-15);
}

TEST(MotionModelTest, CarryPlanarComposesTheCorrectedIncrementWithThePose) {
  const DeadReckoningTable dr(Straight());
  // From (1, 2, π/2) at 0.5 s to 1.0 s: measured (1, 0, 0) over 0.5 s; with s = 1.1 and
  // b = 0.01 the corrected increment is (1.1 cos 0.0025, -1.1 sin 0.0025, -0.005), which the
  // heading π/2 turns to the world (-dy', dx').
  const double pose[3] = {1.0, 2.0, M_PI / 2};
  const double motion[2] = {1.1, 0.01};
  double carried[3];
  PlanarIncrement<double> inc;
  CarryPlanar(dr, pose, 0.5, 1.0, motion, carried, &inc);
  const double dx = 1.1 * 0.9999968750016276, dy = -1.1 * 0.002499997395834147;
  EXPECT_NEAR(inc.dx_m, dx, 1e-12);
  EXPECT_NEAR(inc.dy_m, dy, 1e-12);
  EXPECT_NEAR(carried[0], 1.0 - dy, 1e-12);
  EXPECT_NEAR(carried[1], 2.0 + dx, 1e-12);
  EXPECT_NEAR(carried[2], M_PI / 2 - 0.005, 1e-12);
  // Backwards (t < from): measured (-1, 0, 0) over -0.5 s, the chord turned by +0.0025:
  // (-1.1 cos 0.0025, -1.1 sin 0.0025, +0.005).
  CarryPlanar(dr, pose, 1.0, 0.5, motion, carried, &inc);
  EXPECT_NEAR(inc.dx_m, -dx, 1e-12);
  EXPECT_NEAR(inc.dy_m, dy, 1e-12);
  EXPECT_NEAR(carried[2], M_PI / 2 + 0.005, 1e-12);
}

TEST(MotionModelTest, CarryPoseWithoutCorrectionFollowsTheTable) {
  std::vector<MotionSample> m;
  for (int i = 0; i <= 200; ++i) m.push_back({i * 0.01, 2.0 + std::sin(i * 0.01), 0.3});
  const DeadReckoningTable dr(m);
  const PathSample p = CarryPose(dr, dr.PoseAt(0.4), 1.3, 1.0, 0.0);
  const PathSample truth = dr.PoseAt(1.3);
  EXPECT_NEAR(p.t_s, 1.3, 0.0);
  EXPECT_NEAR(p.x_m, truth.x_m, 1e-12);
  EXPECT_NEAR(p.y_m, truth.y_m, 1e-12);
  EXPECT_NEAR(p.theta_rad, truth.theta_rad, 1e-12);
}

TEST(MotionModelTest, CarryTiltIsFirstOrderEulerAndTheClimbAlongThePitch) {
  // roll' = 0.02 + 0.01 + (-0.03)(0.5) = 0.015, pitch' = -0.03 + 0.02 - 0.02 * 0.5 = -0.02,
  // z' = 0.1 - (-0.03)(2) = 0.16.
  const double tilt[3] = {0.1, 0.02, -0.03};
  double carried[3];
  CarryTilt(tilt, Eigen::Vector3d(0.01, 0.02, 0.5), 2.0, carried);
  EXPECT_NEAR(carried[kTiltZ], 0.16, 1e-15);
  EXPECT_NEAR(carried[kTiltRoll], 0.015, 1e-15);
  EXPECT_NEAR(carried[kTiltPitch], -0.02, 1e-15);
}

// The dead-reckoning factor and CarryPlanar are one model: a pose carried by CarryPlanar over
// a keyframe interval is exactly what the factor expects.
TEST(MotionModelTest, DeadReckoningFactorIsZeroForTheCarriedPose) {
  std::vector<MotionSample> m;
  for (int i = 0; i <= 200; ++i) m.push_back({i * 0.01, 3.0, 0.4 * std::cos(i * 0.02)});
  const DeadReckoningTable dr(m);
  const double t0 = 0.37, t1 = 0.81;
  const PlanarIncrement<double> measured = DeadReckonedIncrement(dr, t0, t1);
  DeadReckoningIncrement inc;
  inc.dx_m = measured.dx_m;
  inc.dy_m = measured.dy_m;
  inc.dtheta_rad = measured.dtheta_rad;
  inc.dt_s = t1 - t0;
  std::unique_ptr<ceres::CostFunction> cost(DeadReckoningCost::Create(inc));
  const double a[3] = {4.0, -1.0, 0.7};
  const double motion[2] = {0.97, 0.02};
  double b[3];
  CarryPlanar(dr, a, t0, t1, motion, b);
  const double* p[] = {a, b, motion};
  double r[3];
  ASSERT_TRUE(cost->Evaluate(p, r, nullptr));
  for (double x : r) EXPECT_NEAR(x, 0.0, 1e-9);
}

}  // namespace
}  // namespace roughlabel::calibration
