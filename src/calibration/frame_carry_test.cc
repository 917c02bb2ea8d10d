// The cached-carry visual factors against the all-in-one autodiff ones (the same maths, so the
// same residuals and Jacobians to rounding) and against central numeric differentiation.
#include "roughlabel/calibration/frame_carry.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "visual_factor_fixture.h"

namespace roughlabel::calibration {
namespace {

// Rounding only: the chained Jacobian sums the same products in another order.
constexpr double kSameMathsTolerance = 1e-12;
// Relative precision of the Jacobian against central differences (cost_functions_test.cc).
constexpr double kJacobianTolerance = 1e-6;

struct Fixture : VisualFactorFixture {
  FrameCarryCache cache;
  int frame = -1;
  Fixture() {
    frame = cache.AddFrame({Timing(), pose.data(), &offset, motion.data(), tilt.data()});
  }
  std::vector<const double*> Params() const {
    return {pose.data(), rig.data(), &offset, landmark.data(), motion.data(), tilt.data()};
  }
};

// What the solver does around a cost with an evaluation callback: the point into the blocks,
// PrepareForEvaluation, then the cost. Lets the gradient checker perturb the carry's blocks.
class ThroughTheCallback : public ceres::CostFunction {
 public:
  ThroughTheCallback(Fixture* f, std::unique_ptr<ceres::CostFunction> cost)
      : f_(f), cost_(std::move(cost)) {
    set_num_residuals(cost_->num_residuals());
    *mutable_parameter_block_sizes() = cost_->parameter_block_sizes();
  }
  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    std::copy(p[0], p[0] + 3, f_->pose.begin());
    f_->offset = p[2][0];
    std::copy(p[4], p[4] + 2, f_->motion.begin());
    std::copy(p[5], p[5] + 3, f_->tilt.begin());
    f_->cache.PrepareForEvaluation(jacobians != nullptr, true);
    return cost_->Evaluate(p, residuals, jacobians);
  }

 private:
  Fixture* f_;
  std::unique_ptr<ceres::CostFunction> cost_;
};

void ExpectSameAs(const ceres::CostFunction& carried, const ceres::CostFunction& reference,
                  const std::vector<const double*>& params) {
  const int n = reference.num_residuals();
  std::vector<double> r_ref(n), r(n);
  std::vector<std::vector<double>> j_ref, j;
  std::vector<double*> jp_ref, jp;
  for (int size : reference.parameter_block_sizes()) {
    j_ref.emplace_back(n * size, 0.0);
    j.emplace_back(n * size, 0.0);
  }
  for (size_t b = 0; b < j.size(); ++b) {
    jp_ref.push_back(j_ref[b].data());
    jp.push_back(j[b].data());
  }
  ASSERT_TRUE(reference.Evaluate(params.data(), r_ref.data(), jp_ref.data()));
  ASSERT_TRUE(carried.Evaluate(params.data(), r.data(), jp.data()));
  for (int i = 0; i < n; ++i)
    EXPECT_NEAR(r[i], r_ref[i], kSameMathsTolerance * (1 + std::abs(r_ref[i])));
  for (size_t b = 0; b < j.size(); ++b) {
    for (size_t k = 0; k < j[b].size(); ++k) {
      EXPECT_NEAR(j[b][k], j_ref[b][k], kSameMathsTolerance * (1 + std::abs(j_ref[b][k])))
          << "block " << b << " entry " << k;
    }
  }
  // Residuals alone (the cache's values without Jacobians).
  std::vector<double> r_only(n);
  ASSERT_TRUE(carried.Evaluate(params.data(), r_only.data(), nullptr));
  for (int i = 0; i < n; ++i) EXPECT_DOUBLE_EQ(r_only[i], r[i]);
}

void ExpectJacobiansMatch(Fixture* f, std::unique_ptr<ceres::CostFunction> cost) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "ceres::GradientChecker is checked in the Release build only "
                  "(cost_functions_test.cc)";
#endif
  ThroughTheCallback wrapped(f, std::move(cost));
  const std::vector<const ceres::Manifold*> manifolds = {
      nullptr, f->rig_manifold.get(), nullptr, nullptr, nullptr, nullptr};
  ceres::NumericDiffOptions nd;
  nd.ridders_relative_initial_step_size = 1e-4;  // inside one IMU interval
  ceres::GradientChecker checker(&wrapped, &manifolds, nd);
  ceres::GradientChecker::ProbeResults results;
  const std::vector<double*> start = {f->pose.data(),     f->rig.data(),    &f->offset,
                                      f->landmark.data(), f->motion.data(), f->tilt.data()};
  // The checker reads the point from copies: keep the fixture's blocks as the start.
  std::vector<std::vector<double>> copies;
  std::vector<const double*> p;
  for (size_t b = 0; b < start.size(); ++b) {
    const int size = wrapped.parameter_block_sizes()[b];
    copies.emplace_back(start[b], start[b] + size);
  }
  for (const auto& c : copies) p.push_back(c.data());
  EXPECT_TRUE(checker.Probe(p.data(), kJacobianTolerance, &results)) << results.error_log;
  EXPECT_LT(results.maximum_relative_error, kJacobianTolerance);
}

TEST(FrameCarry, ReprojectionEqualsTheAutodiffFactor) {
  Fixture f;
  f.cache.Update(true);
  const PinholeCamera cam = SyntheticCamera();
  const CarriedReprojectionCost carried(&f.cache, f.frame, cam, Eigen::Vector2d(500, 400), 1.3);
  std::unique_ptr<ceres::CostFunction> reference(
      ReprojectionCost::Create(f.Timing(), cam, Eigen::Vector2d(500, 400), 1.3));
  ExpectSameAs(carried, *reference, f.Params());
}

TEST(FrameCarry, DepthEqualsTheAutodiffFactor) {
  Fixture f;
  f.cache.Update(true);
  const CarriedDepthCost carried(&f.cache, f.frame, 11.0, 0.3);
  std::unique_ptr<ceres::CostFunction> reference(DepthCost::Create(f.Timing(), 11.0, 0.3));
  ExpectSameAs(carried, *reference, f.Params());
}

TEST(FrameCarry, JacobiansMatchNumericDifferentiationThroughTheCallback) {
  Fixture f;
  f.cache.Update(true);
  ExpectJacobiansMatch(
      &f, std::make_unique<CarriedReprojectionCost>(&f.cache, f.frame, SyntheticCamera(),
                                                    Eigen::Vector2d(500, 400), 1.3));
  ExpectJacobiansMatch(&f, std::make_unique<CarriedDepthCost>(&f.cache, f.frame, 11.0, 0.3));
}

TEST(FrameCarry, ResidualsThenJacobiansAtOnePointRecomputeTheJacobian) {
  Fixture f;
  f.cache.PrepareForEvaluation(false, true);
  f.cache.PrepareForEvaluation(true, false);  // Ceres: the Jacobian at the point just evaluated
  const CarriedDepthCost carried(&f.cache, f.frame, 11.0, 0.3);
  std::unique_ptr<ceres::CostFunction> reference(DepthCost::Create(f.Timing(), 11.0, 0.3));
  ExpectSameAs(carried, *reference, f.Params());
}

TEST(FrameCarry, AStaleCacheIsAProgrammerError) {
  Fixture f;
  f.cache.Update(false);
  const CarriedDepthCost carried(&f.cache, f.frame, 11.0, 0.3);
  f.offset += 0.001;  // the blocks moved, the cache was not updated
  double r;
  EXPECT_DEATH(carried.Evaluate(f.Params().data(), &r, nullptr), "FrameCarryCache is stale");
}

TEST(FrameCarry, JacobiansFromACacheUpdatedWithoutThemAreAProgrammerError) {
  Fixture f;
  f.cache.Update(false);
  const CarriedDepthCost carried(&f.cache, f.frame, 11.0, 0.3);
  double r, j[7];
  double* jacobians[] = {nullptr, j, nullptr, nullptr, nullptr, nullptr};
  EXPECT_DEATH(carried.Evaluate(f.Params().data(), &r, jacobians), "without Jacobians");
}

TEST(FrameCarry, ANaNBlockIsNotMistakenForAStaleCache) {
  Fixture f;
  f.offset = std::numeric_limits<double>::quiet_NaN();  // a diverged solve
  f.cache.Update(false);
  const CarriedDepthCost carried(&f.cache, f.frame, 11.0, 0.3);
  double r = 0;
  carried.Evaluate(f.Params().data(), &r, nullptr);  // no CHECK failure
  EXPECT_TRUE(std::isnan(r));
}

}  // namespace
}  // namespace roughlabel::calibration
