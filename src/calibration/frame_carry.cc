#include "roughlabel/calibration/frame_carry.h"

#include <glog/logging.h>

#include <algorithm>
#include <cstring>

namespace roughlabel::calibration {

namespace {

// Columns of the carry's inputs in its Jacobian (and in the jets below).
constexpr int kColPose = 0;
constexpr int kColOffset = kColPose + kPoseSize;
constexpr int kColMotion = kColOffset + kOffsetSize;
constexpr int kColTilt = kColMotion + kMotionSize;

// The carry's inputs, read from the blocks, in column order.
std::array<double, kCarryInputSize> Inputs(const double* pose, const double* offset,
                                           const double* motion, const double* tilt) {
  std::array<double, kCarryInputSize> in;
  std::copy(pose, pose + kPoseSize, in.begin() + kColPose);
  in[kColOffset] = offset[0];
  std::copy(motion, motion + kMotionSize, in.begin() + kColMotion);
  std::copy(tilt, tilt + kTiltSize, in.begin() + kColTilt);
  return in;
}

// The carry blocks' values the cost was given are the ones the cache was computed from (a
// stale cache is a programmer error: Update() was not called after the blocks changed).
void CheckInputs(const CarriedFrame& c, double const* const* parameters, bool jacobians) {
  const std::array<double, kCarryInputSize> in =
      Inputs(parameters[0], parameters[2], parameters[4], parameters[5]);
  // Bitwise: a NaN block (a diverged solve) is the same NaN the cache saw, not a stale cache.
  CHECK(std::memcmp(in.data(), c.inputs.data(), sizeof(in)) == 0)
      << "FrameCarryCache is stale: call Update() after changing the parameter blocks";
  CHECK(!jacobians || c.has_jacobian)
      << "FrameCarryCache was updated without Jacobians: call Update(true)";
}

// Residual r(carried, rig, landmark) with its Jacobians: r differentiated by 16-wide jets over
// (carried, rig, landmark), the carry blocks' columns chained through the cached carry
// Jacobian. Block order: pose, rig, offset, landmark, motion, tilt (the costs' blocks).
template <int kResiduals, typename Residual>
bool EvaluateThroughCarry(const FrameCarryCache& cache, int frame, double const* const* parameters,
                          double* residuals, double** jacobians, const Residual& residual) {
  const CarriedFrame& c = cache.frame(frame);
  if (jacobians == nullptr) {
    return residual(c.value.data(), parameters[1], parameters[3], residuals);
  }
  constexpr int kCarriedCol = 0, kRigCol = kCarriedSize, kLandmarkCol = kRigCol + kRigSize;
  using Jet = ceres::Jet<double, kLandmarkCol + kLandmarkSize>;
  Jet carried[kCarriedSize], rig[kRigSize], landmark[kLandmarkSize], r[kResiduals];
  for (int a = 0; a < kCarriedSize; ++a) carried[a] = Jet(c.value[a], kCarriedCol + a);
  for (int j = 0; j < kRigSize; ++j) rig[j] = Jet(parameters[1][j], kRigCol + j);
  for (int j = 0; j < kLandmarkSize; ++j) landmark[j] = Jet(parameters[3][j], kLandmarkCol + j);
  if (!residual(carried, rig, landmark, r)) return false;
  for (int i = 0; i < kResiduals; ++i) residuals[i] = r[i].a;
  if (jacobians[1] != nullptr) {
    for (int i = 0; i < kResiduals; ++i) {
      for (int j = 0; j < kRigSize; ++j) jacobians[1][i * kRigSize + j] = r[i].v[kRigCol + j];
    }
  }
  if (jacobians[3] != nullptr) {
    for (int i = 0; i < kResiduals; ++i) {
      for (int j = 0; j < kLandmarkSize; ++j) {
        jacobians[3][i * kLandmarkSize + j] = r[i].v[kLandmarkCol + j];
      }
    }
  }
  // Chain rule: d r / d block = (d r / d carried) (d carried / d block).
  struct CarryBlock {
    int index, col, size;
  };
  for (const CarryBlock& b :
       {CarryBlock{0, kColPose, kPoseSize}, CarryBlock{2, kColOffset, 1},
        CarryBlock{4, kColMotion, kMotionSize}, CarryBlock{5, kColTilt, kTiltSize}}) {
    if (jacobians[b.index] == nullptr) continue;
    for (int i = 0; i < kResiduals; ++i) {
      for (int j = 0; j < b.size; ++j) {
        double sum = 0.0;
        for (int a = 0; a < kCarriedSize; ++a) {
          sum += r[i].v[kCarriedCol + a] * c.jacobian[a * kCarryInputSize + b.col + j];
        }
        jacobians[b.index][i * b.size + j] = sum;
      }
    }
  }
  return true;
}

}  // namespace

int FrameCarryCache::AddFrame(const Frame& frame) {
  CHECK(frame.timing.dr != nullptr && frame.pose && frame.offset && frame.motion && frame.tilt);
  frames_.push_back(frame);
  carried_.emplace_back();
  have_jacobians_ = false;
  return static_cast<int>(frames_.size()) - 1;
}

void FrameCarryCache::PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) {
  // Ceres may evaluate the residuals at a point first and the Jacobians there afterwards.
  if (new_evaluation_point || (evaluate_jacobians && !have_jacobians_)) {
    Update(evaluate_jacobians);
  }
}

void FrameCarryCache::Update(bool with_jacobians) {
  using Jet = ceres::Jet<double, kCarryInputSize>;
  for (size_t f = 0; f < frames_.size(); ++f) {
    const Frame& frame = frames_[f];
    CarriedFrame& out = carried_[f];
    const std::array<double, kCarryInputSize> in =
        Inputs(frame.pose, frame.offset, frame.motion, frame.tilt);
    out.inputs = in;
    out.has_jacobian = with_jacobians;
    if (!with_jacobians) {
      CarryFrame(frame.timing, frame.pose, frame.offset, frame.motion, frame.tilt,
                 out.value.data());
      continue;
    }
    Jet x[kCarryInputSize], carried[kCarriedSize];
    for (int j = 0; j < kCarryInputSize; ++j) x[j] = Jet(in[j], j);
    CarryFrame(frame.timing, x + kColPose, x + kColOffset, x + kColMotion, x + kColTilt, carried);
    for (int a = 0; a < kCarriedSize; ++a) {
      out.value[a] = carried[a].a;
      for (int j = 0; j < kCarryInputSize; ++j) {
        out.jacobian[a * kCarryInputSize + j] = carried[a].v[j];
      }
    }
  }
  have_jacobians_ = with_jacobians;
}

bool CarriedReprojectionCost::Evaluate(double const* const* parameters, double* residuals,
                                       double** jacobians) const {
  CheckInputs(cache_->frame(frame_), parameters, jacobians != nullptr);
  return EvaluateThroughCarry<2>(
      *cache_, frame_, parameters, residuals, jacobians,
      [this](const auto* carried, const auto* rig, const auto* landmark, auto* r) {
        return ReprojectionResidual(camera_, pixel_, sigma_px_,
                                    CameraPointFromCarried(carried, rig, landmark), r);
      });
}

bool CarriedDepthCost::Evaluate(double const* const* parameters, double* residuals,
                                double** jacobians) const {
  CheckInputs(cache_->frame(frame_), parameters, jacobians != nullptr);
  return EvaluateThroughCarry<1>(
      *cache_, frame_, parameters, residuals, jacobians,
      [this](const auto* carried, const auto* rig, const auto* landmark, auto* r) {
        r[0] = (CameraPointFromCarried(carried, rig, landmark).z() - depth_m_) / sigma_m_;
        return true;
      });
}

}  // namespace roughlabel::calibration
