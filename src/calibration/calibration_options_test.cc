// CalibrationOptions::Check() on bad values, and Calibrate() refusing them first.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "roughlabel/calibration/calibrator.h"

namespace roughlabel::calibration {
namespace {

// Check(): the message names the field in backquotes with the value; NaN is refused.
TEST(CalibrationOptionsTest, CheckNamesTheBadField) {
  EXPECT_TRUE(CalibrationOptions().Check().ok()) << CalibrationOptions().Check().message();
  const auto message = [](auto set) {
    CalibrationOptions o;
    set(o);
    return o.Check().message();
  };
  EXPECT_EQ(message([](CalibrationOptions& o) { o.pixel_sigma_px = -1; }),
            "`pixel_sigma_px` must be in (0, 1e6] (got -1)");
  EXPECT_EQ(message([](CalibrationOptions& o) { o.pixel_sigma_px = 1e300; }),
            "`pixel_sigma_px` must be in (0, 1e6] (got 1e+300)");
  EXPECT_EQ(message([](CalibrationOptions& o) { o.dr_speed_sigma_mps = 1e300; }),
            "`dr_speed_sigma_mps` must be in [0, 1e6] (got 1e+300)");
  EXPECT_EQ(message([](CalibrationOptions& o) { o.accel_noise_density = 1e300; }),
            "`accel_noise_density` must be in (0, 1e6] (got 1e+300)");
  // Ceres' own check accepts these two.
  EXPECT_EQ(message([](CalibrationOptions& o) { o.ceres.max_num_iterations = 1000000; }),
            "`ceres.max_num_iterations` must be in 0..100000 (got 1000000)");
  EXPECT_EQ(message([](CalibrationOptions& o) { o.ceres.function_tolerance = INFINITY; }),
            "`ceres.function_tolerance` must be in [0, 1] (got inf)");
  EXPECT_NE(
      message([](CalibrationOptions& o) { o.loss_scale = std::nan(""); }).find("`loss_scale`"),
      std::string::npos);
  EXPECT_NE(message([](CalibrationOptions& o) { o.dr_min_sigma_m = 0; }).find("`dr_min_sigma_m`"),
            std::string::npos);
  EXPECT_NE(message([](CalibrationOptions& o) {
              o.dr_speed_sigma_mps = -0.1;
            }).find("`dr_speed_sigma_mps` must be in [0, 1e6]"),
            std::string::npos);
  EXPECT_NE(message([](CalibrationOptions& o) {
              o.reanchor_threshold_s = INFINITY;
            }).find("`reanchor_threshold_s`"),
            std::string::npos);
  EXPECT_NE(
      message([](CalibrationOptions& o) { o.rest_min_samples = 0; }).find("`rest_min_samples`"),
      std::string::npos);
  EXPECT_NE(message([](CalibrationOptions& o) { o.gravity_mps2 = 1; }).find("`gravity_mps2`"),
            std::string::npos);
  EXPECT_NE(message([](CalibrationOptions& o) {
              o.estimate_body_tilt = false;
            }).find("`accelerometer_factor` needs `estimate_body_tilt`"),
            std::string::npos);
  EXPECT_TRUE(message([](CalibrationOptions& o) {
                o.estimate_body_tilt = false;
                o.accelerometer_factor = false;
              }).empty());
  EXPECT_NE(message([](CalibrationOptions& o) {
              o.ceres.max_num_iterations = -1;
            }).find("`ceres.max_num_iterations`"),
            std::string::npos);
  EXPECT_NE(message([](CalibrationOptions& o) { o.ceres.num_threads = 0; }).find("`ceres`"),
            std::string::npos);
}

TEST(CalibrationOptionsTest, CalibrateRefusesBadOptionsBeforeLookingAtTheProblem) {
  CalibrationOptions o;
  o.outlier_threshold_px = -1;
  const auto r = Calibrate(CalibrationProblem(), o);  // an empty problem: not even 3 keyframes
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("`outlier_threshold_px`"), std::string::npos)
      << r.status().message();
}

TEST(CalibrationOptionsTest, RobustLossNamesRoundTrip) {
  for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    const auto parsed = ParseRobustLoss(RobustLossName(loss));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, loss);
  }
  EXPECT_EQ(ParseRobustLoss("tukey").status().message(),
            "`loss` must be huber, cauchy or none, not 'tukey'");
}

TEST(CalibrationOptionsTest, TheSharedCarryRefusesCeresOptionsThatBypassItsCallback) {
  for (const bool gradients : {true, false}) {
    CalibrationOptions o;
    o.ceres.check_gradients = gradients;
    o.ceres.use_inner_iterations = !gradients;
    EXPECT_NE(o.Check().message().find("`shared_frame_carry`=false"), std::string::npos);
    o.shared_frame_carry = false;
    EXPECT_TRUE(o.Check().ok()) << o.Check().message();
  }
}

TEST(CalibrationOptionsTest, LinearSolverNamesRoundTripAndTheDefaultIsSparseSchur) {
  EXPECT_EQ(LinearSolverName(DefaultCalibrationSolverOptions()), "sparse_schur");
  for (const std::string name : {"sparse_schur", "dense_schur", "iterative_schur"}) {
    ceres::Solver::Options o = DefaultCalibrationSolverOptions();
    ASSERT_TRUE(SetLinearSolver(name, &o).ok()) << name;
    EXPECT_EQ(LinearSolverName(o), name);
  }
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  EXPECT_EQ(SetLinearSolver("dense_qr", &o).message(),
            "`linear_solver` must be sparse_schur, dense_schur or iterative_schur, not 'dense_qr'");
  EXPECT_EQ(o.linear_solver_type, ceres::DENSE_QR);  // unchanged on an error
}

}  // namespace
}  // namespace roughlabel::calibration
