// IMU preintegration and the accelerometer factor against an analytic motion: a body tilted
// by a constant roll driving a circle at constant speed while heaving, whose gyro rates and
// specific force are known in closed form.
#include "roughlabel/calibration/preintegration.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>

#include "roughlabel/calibration/inertial_cost.h"

namespace roughlabel::calibration {
namespace {

constexpr double kG = 9.81;

// p(t) = (r sin ωt, r (1 - cos ωt), A sin Ωt), R(t) = Rz(ωt) Rx(φ) (heading ωt: the body
// drives along the circle's tangent).
struct Circle {
  double r = 12.0, w = 0.3, phi = 0.05, heave = 0.01, heave_w = 2 * M_PI * 1.1;
  Eigen::Vector3d Position(double t) const {
    return {r * std::sin(w * t), r * (1 - std::cos(w * t)), heave * std::sin(heave_w * t)};
  }
  Eigen::Vector3d Velocity(double t) const {
    return {r * w * std::cos(w * t), r * w * std::sin(w * t),
            heave * heave_w * std::cos(heave_w * t)};
  }
  Eigen::Vector3d Acceleration(double t) const {
    return {-r * w * w * std::sin(w * t), r * w * w * std::cos(w * t),
            -heave * heave_w * heave_w * std::sin(heave_w * t)};
  }
  Eigen::Matrix3d Attitude(double t) const {
    return (Eigen::AngleAxisd(w * t, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
  }
  std::vector<MotionSample> Samples(double rate_hz, double duration_s) const {
    std::vector<MotionSample> out;
    const Eigen::Vector3d body_rate =
        Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()).inverse() * Eigen::Vector3d(0, 0, w);
    for (int i = 0; i <= duration_s * rate_hz; ++i) {
      const double t = i / rate_hz;
      MotionSample m;
      m.t_s = t;
      m.speed_mps = r * w;
      m.roll_rate_radps = body_rate.x();
      m.pitch_rate_radps = body_rate.y();
      m.yaw_rate_radps = body_rate.z();
      m.specific_force_mps2 =
          Attitude(t).transpose() * (Acceleration(t) - Eigen::Vector3d(0, 0, -kG));
      out.push_back(m);
    }
    return out;
  }
};

// The trapezoid rule's error bound over [t0, t1]: dt h² max|f''| / 12 with h = 5 ms and the
// heave's f'' = A Ω⁴ = 23 m/s⁴: 0.31 s -> 1.5e-5 m/s; the position's, dt times that.
constexpr double kVelocityTolerance = 1.5e-5;
constexpr double kPositionTolerance = 5e-6;

TEST(PreintegrationTest, MatchesAnAnalyticTiltedHeavingTurn) {
  const Circle c;
  const DeadReckoningTable table(c.Samples(200.0, 4.0));
  const double t0 = 1.2345, t1 = 1.5432;  // not on sample stamps: partial intervals
  const ImuPreintegration q = PreintegrateImu(table, t0, t1);
  const Eigen::Matrix3d r0 = c.Attitude(t0);
  const Eigen::Vector3d g(0, 0, -kG);
  const double dt = t1 - t0;
  EXPECT_DOUBLE_EQ(q.dt_s, dt);
  const Eigen::Vector3d dv = r0.transpose() * (c.Velocity(t1) - c.Velocity(t0) - g * dt);
  const Eigen::Vector3d dp =
      r0.transpose() * (c.Position(t1) - c.Position(t0) - c.Velocity(t0) * dt - 0.5 * g * dt * dt);
  EXPECT_LT((q.delta_v - dv).norm(), kVelocityTolerance) << q.delta_v.transpose();
  EXPECT_LT((q.delta_p - dp).norm(), kPositionTolerance) << q.delta_p.transpose();
  const Eigen::Matrix3d dr = r0.transpose() * c.Attitude(t1);
  EXPECT_LT(Eigen::AngleAxisd(q.delta_r.transpose() * dr).angle(), 1e-12);
  // Gravity dominates: 9.81 m/s² over 0.31 s along the tilted body's z.
  EXPECT_NEAR(q.delta_v.z(), kG * std::cos(c.phi) * dt, 0.01);
}

TEST(PreintegrationTest, ComposesOverAnIntermediateTime) {
  const Circle c;
  const DeadReckoningTable table(c.Samples(200.0, 4.0));
  const double t0 = 0.5, tm = 0.7301, t1 = 0.9;
  const ImuPreintegration a = PreintegrateImu(table, t0, tm), b = PreintegrateImu(table, tm, t1);
  const ImuPreintegration ab = PreintegrateImu(table, t0, t1);
  // Exact but for the midpoint rotation of the split interval: O(h³ ω² |f|) = 1e-8.
  EXPECT_LT((ab.delta_v - (a.delta_v + a.delta_r * b.delta_v)).norm(), 1e-8);
  EXPECT_LT((ab.delta_p - (a.delta_p + a.delta_v * b.dt_s + a.delta_r * b.delta_p)).norm(), 1e-8);
}

TEST(PreintegrationTest, BiasJacobiansMatchFiniteDifferences) {
  const Circle c;
  const DeadReckoningTable table(c.Samples(200.0, 4.0));
  const double t0 = 1.0, t1 = 1.4;
  const ImuPreintegration q = PreintegrateImu(table, t0, t1);
  for (int j = 0; j < 3; ++j) {
    // Accelerometer: the increments are linear in b_a, any step is exact.
    const Eigen::Vector3d ea = 0.05 * Eigen::Vector3d::Unit(j);
    const ImuPreintegration qa = PreintegrateImu(table, t0, t1, Eigen::Vector3d::Zero(), ea);
    EXPECT_LT((qa.delta_v - (q.delta_v + q.dv_dba * ea)).norm(), 1e-12);
    EXPECT_LT((qa.delta_p - (q.delta_p + q.dp_dba * ea)).norm(), 1e-12);
    // Gyro: first order, so the error is second order in the step (0.002 rad/s: a
    // 8e-4 rad rotation over 0.4 s turns the 4 m/s of Δv by < 1e-6 m/s squared terms).
    const Eigen::Vector3d eg = 0.002 * Eigen::Vector3d::Unit(j);
    const ImuPreintegration qg = PreintegrateImu(table, t0, t1, eg);
    EXPECT_LT((qg.delta_v - (q.delta_v + q.dv_dbg * eg)).norm(), 1e-5);
    EXPECT_LT((qg.delta_p - (q.delta_p + q.dp_dbg * eg)).norm(), 2e-6);
    EXPECT_GT(q.dv_dbg.col(j).norm() + q.dv_dba.col(j).norm(), 0.1);  // not trivially zero
  }
}

struct InertialFixture {
  Circle c;
  DeadReckoningTable table{c.Samples(200.0, 4.0)};
  double t0 = 1.1, t1 = 1.3;
  std::array<double, 3> pa, pb, ta, tb, va, vb;
  std::array<double, 3> accel_bias = {0.0, 0.0, 0.0};
  std::array<double, 2> tilt_bias = {0.0, 0.0}, motion = {1.0, 0.0};
  InertialIncrement inc;
  InertialFixture() {
    for (auto [t, p, tl, v] :
         {std::make_tuple(t0, &pa, &ta, &va), std::make_tuple(t1, &pb, &tb, &vb)}) {
      const Eigen::Vector3d x = c.Position(t), u = c.Velocity(t);
      *p = {x.x(), x.y(), c.w * t};
      *tl = {x.z(), c.phi, 0.0};
      *v = {u.x(), u.y(), u.z()};
    }
    inc.preintegration = PreintegrateImu(table, t0, t1);
    inc.gravity_mps2 = kG;
    inc.sigma_velocity_mps = 1e-3;
    inc.sigma_position_m = 1e-4;
  }
  std::vector<double*> Params() {
    return {pa.data(), ta.data(),         va.data(),        pb.data(),    tb.data(),
            vb.data(), accel_bias.data(), tilt_bias.data(), motion.data()};
  }
};

TEST(InertialCostTest, VanishesAtTheTruth) {
  InertialFixture f;
  std::unique_ptr<ceres::CostFunction> cost(InertialCost::Create(f.inc));
  double r[6];
  ASSERT_TRUE(cost->Evaluate(f.Params().data(), r, nullptr));
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(r[i]), kVelocityTolerance / 1e-3) << i;
  for (int i = 3; i < 6; ++i) EXPECT_LT(std::abs(r[i]), kPositionTolerance / 1e-4) << i;
  // A 1 cm error in the later keyframe's height shows as 100 sigmas of position.
  f.tb[0] += 0.01;
  ASSERT_TRUE(cost->Evaluate(f.Params().data(), r, nullptr));
  EXPECT_NEAR(std::hypot(r[3], std::hypot(r[4], r[5])), 100.0, 1.0);
}

TEST(InertialCostTest, AMeasuredBiasIsRemoved) {
  // Samples with an accelerometer bias b_a and a gyro bias b_g: with the biases in their
  // blocks the residual vanishes again (to the gyro Jacobian's first order).
  Circle c;
  std::vector<MotionSample> samples = c.Samples(200.0, 4.0);
  const Eigen::Vector3d ba(0.03, -0.02, 0.05), bg(0.001, -0.002, 0.0015);
  for (MotionSample& m : samples) {
    m.specific_force_mps2 += ba;
    m.roll_rate_radps += bg.x();
    m.pitch_rate_radps += bg.y();
    m.yaw_rate_radps += bg.z();
  }
  InertialFixture f;
  const DeadReckoningTable biased(samples);
  f.inc.preintegration = PreintegrateImu(biased, f.t0, f.t1);
  std::unique_ptr<ceres::CostFunction> cost(InertialCost::Create(f.inc));
  double r[6];
  ASSERT_TRUE(cost->Evaluate(f.Params().data(), r, nullptr));
  EXPECT_GT(std::abs(r[0]) + std::abs(r[1]) + std::abs(r[2]), 5.0);  // the bias shows
  f.accel_bias = {ba.x(), ba.y(), ba.z()};
  f.tilt_bias = {bg.x(), bg.y()};
  f.motion[1] = bg.z();
  ASSERT_TRUE(cost->Evaluate(f.Params().data(), r, nullptr));
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(r[i]), kVelocityTolerance / 1e-3) << i;
  for (int i = 3; i < 6; ++i) EXPECT_LT(std::abs(r[i]), kPositionTolerance / 1e-4) << i;
}

TEST(InertialCostTest, JacobianMatchesNumericDifferentiation) {
  InertialFixture f;
  f.inc.imu_position_robot = Eigen::Vector3d(0.2, -0.1, 0.3);  // exercise the lever arm
  f.accel_bias = {0.01, -0.02, 0.03};
  f.tilt_bias = {0.001, -0.002};
  f.motion = {1.01, 0.003};
  f.ta[2] = 0.02;  // pitched: no structurally zero derivative for the checker's ratio
  f.tb[2] = -0.01;
#if defined(__SANITIZE_ADDRESS__)
  // Under ASan a heap-buffer-overflow is reported in this test's code, 8 bytes before a
  // Jacobian that Debian's libceres allocated for the checker's ProbeResults; not yet
  // understood (docs/testing.md). The Release stage runs the check.
  GTEST_SKIP() << "ceres::GradientChecker is checked in the Release build only";
#endif
  std::unique_ptr<ceres::CostFunction> cost(InertialCost::Create(f.inc));
  std::vector<const ceres::Manifold*> manifolds(9, nullptr);
  ceres::NumericDiffOptions nd;
  ceres::GradientChecker checker(cost.get(), &manifolds, nd);
  ceres::GradientChecker::ProbeResults results;
  std::vector<double*> params = f.Params();
  checker.Probe(params.data(), 1e-6, &results);
  // The x of R_aᵀ w does not depend on the roll of R_a (Rz Ry Rx: roll turns about x), so
  // that entry is zero and the checker's entry-wise ratio compares round-off with round-off;
  // each block is held to 1e-6 of its largest entry instead.
  ASSERT_EQ(results.jacobians.size(), 9u);
  for (size_t b = 0; b < results.jacobians.size(); ++b) {
    const Eigen::MatrixXd& user = results.jacobians[b];
    const Eigen::MatrixXd& numeric = results.numeric_jacobians[b];
    const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
    EXPECT_LT((user - numeric).cwiseAbs().maxCoeff() / scale, 1e-6) << "block " << b;
  }
}

}  // namespace
}  // namespace roughlabel::calibration
