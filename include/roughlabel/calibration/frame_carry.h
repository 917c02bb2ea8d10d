// The visual factors evaluated through one carried pose per frame (issue 19's calibration time).
//
// Every observation of a keyframe carries the same keyframe pose to the same frame time
// (visual_cost.h: CarryFrame); with ~90 observations a keyframe, autodiff of that carry in
// every residual was about half of the solve's Jacobian time. FrameCarryCache, a Ceres
// EvaluationCallback, computes each frame's carried pose and its 6x9 Jacobian once per
// evaluation point; the cost functions below differentiate only the rest
// (CameraPointFromCarried and the residual, 16-wide jets) and chain the two. The maths is
// ReprojectionCost's and DepthCost's, term for term (frame_carry_test.cc checks both against
// them and against numeric differentiation).
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <array>
#include <vector>

#include "roughlabel/calibration/visual_cost.h"

namespace roughlabel::calibration {

// The carry's inputs, in the order of its Jacobian's columns: pose (3), offset (1), motion (2),
// tilt (3).
constexpr int kCarryInputSize = kPoseSize + kOffsetSize + kMotionSize + kTiltSize;

struct CarriedFrame {
  // The blocks' values it was computed from (pose, offset, motion, tilt): the costs check them.
  std::array<double, kCarryInputSize> inputs{};
  std::array<double, kCarriedSize> value{};
  // d value / d (pose, offset, motion, tilt), row-major kCarriedSize x kCarryInputSize; valid
  // after an update with Jacobians.
  std::array<double, kCarriedSize * kCarryInputSize> jacobian{};
  bool has_jacobian = false;  // the last update computed `jacobian`
};

class FrameCarryCache : public ceres::EvaluationCallback {
 public:
  // A frame's timing and its keyframe's parameter blocks (the solver's memory: read at every
  // update).
  struct Frame {
    FrameTiming timing;
    const double* pose = nullptr;
    const double* offset = nullptr;
    const double* motion = nullptr;
    const double* tilt = nullptr;
  };
  // Returns the frame's index for the cost functions.
  int AddFrame(const Frame& frame);
  // Ceres calls it before each evaluation, with the parameter blocks at the evaluation point.
  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override;
  // Recomputes every frame from the parameter blocks' current values: call it before
  // evaluating a cost function outside ceres::Solve (the solver's last evaluation point may
  // be a rejected step).
  void Update(bool with_jacobians);
  const CarriedFrame& frame(int index) const { return carried_[index]; }
  int num_frames() const { return static_cast<int>(frames_.size()); }

 private:
  std::vector<Frame> frames_;
  std::vector<CarriedFrame> carried_;
  bool have_jacobians_ = false;
};

// ReprojectionCost through the cache: 2 residuals, blocks pose, rig, offset, landmark, motion,
// tilt (the carry's blocks are read from the cache, not from `parameters`).
class CarriedReprojectionCost
    : public ceres::SizedCostFunction<2, kPoseSize, kRigSize, kOffsetSize, kLandmarkSize,
                                      kMotionSize, kTiltSize> {
 public:
  CarriedReprojectionCost(const FrameCarryCache* cache, int frame, const PinholeCamera& camera,
                          const Eigen::Vector2d& pixel, double sigma_px)
      : cache_(cache), frame_(frame), camera_(camera), pixel_(pixel), sigma_px_(sigma_px) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const FrameCarryCache* cache_;
  int frame_;
  PinholeCamera camera_;
  Eigen::Vector2d pixel_;
  double sigma_px_;
};

// DepthCost through the cache: 1 residual, the same blocks.
class CarriedDepthCost : public ceres::SizedCostFunction<1, kPoseSize, kRigSize, kOffsetSize,
                                                         kLandmarkSize, kMotionSize, kTiltSize> {
 public:
  CarriedDepthCost(const FrameCarryCache* cache, int frame, double depth_m, double sigma_m)
      : cache_(cache), frame_(frame), depth_m_(depth_m), sigma_m_(sigma_m) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const FrameCarryCache* cache_;
  int frame_;
  double depth_m_;
  double sigma_m_;
};

}  // namespace roughlabel::calibration
