// The calibration factor graph of one solve (SPEC §8), built and solved in named steps:
// Validate, InitialiseVariables, AddParameterBlocks, AddVisualFactors, AddMotionFactors,
// AddPriors, Solve, RemoveOutliersAndResolve, Extract, ComputeCovariance (calibration_graph.cc:
// validation and variables; calibration_factors.cc: factors; calibration_solve.cc: the rest).
// Internal to the calibrator (calibrator.h's Calibrate drives it, once or twice).
//
// Ceres's results depend on the order in which blocks are added, so the steps add them in a
// fixed order (rig, offset, motion, poses, tilts, tilt bias; then the visual factors landmark
// by landmark, the motion factors keyframe by keyframe, the priors), and, in the last bits, on
// the blocks' addresses (Ceres orders an elimination group and the covariance by address):
// the keyframe blocks live in one array and the session-wide blocks in one struct, so that
// order does not depend on the allocator's history.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <array>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "roughlabel/calibration/calibrator.h"
#include "roughlabel/calibration/frame_carry.h"
#include "roughlabel/calibration/parameter_blocks.h"
#include "roughlabel/calibration/propagation.h"
#include "warm_start.h"

namespace roughlabel::calibration::internal {

// The per-keyframe variables (parameter_blocks.h), at the keyframe's IMU time.
struct KeyframeState {
  std::array<double, kPoseSize> pose{};
  std::array<double, kTiltSize> tilt{};          // z, roll, pitch
  std::array<double, kVelocitySize> velocity{};  // with the accelerometer factor
};

// robot_from_cam as the rig block: quaternion (x, y, z, w), camera position.
struct RigBlock {
  std::array<double, kRigSize> values{};
  static RigBlock FromRobotFromCam(const Eigen::Isometry3d& robot_from_cam);
  Eigen::Quaterniond Rotation() const;  // normalised
  Eigen::Isometry3d RobotFromCam() const;
  double* data() { return values.data(); }
};

struct MotionBlock {
  std::array<double, kMotionSize> values = {1.0, 0.0};
  double speed_scale() const { return values[kSpeedScale]; }
  double yaw_rate_bias_radps() const { return values[kYawRateBias]; }
  double* data() { return values.data(); }
};

// The session-wide blocks.
struct GlobalBlocks {
  RigBlock rig;
  double offset = 0.0;  // time_offset_s
  MotionBlock motion;
  std::array<double, kTiltBiasSize> tilt_bias = {0.0, 0.0};
  std::array<double, kAccelBiasSize> accel_bias = {0.0, 0.0, 0.0};
};

struct LandmarkBlock {
  std::array<double, kLandmarkSize> position{};
  int track = 0;      // index into CalibrationProblem::tracks
  bool used = false;  // in the problem (two usable observations, not removed as an outlier)
};

// One observation's factors: its reprojection and, with a valid depth, its depth, on the same
// parameter blocks; removed together.
struct VisualObservation {
  int landmark = 0;
  std::vector<double*> params;                  // pose, rig, offset, landmark, motion, tilt
  ceres::CostFunction* reprojection = nullptr;  // owned by the problem
  ceres::ResidualBlockId reprojection_id = nullptr;
  ceres::CostFunction* depth = nullptr;  // null: no depth factor
  ceres::ResidualBlockId depth_id = nullptr;
  double depth_sigma_m = 0.0;
};

// Where a ParameterEstimate's posterior sigma comes from: element `index` of a block's
// marginal standard deviations (the rig's six: rotation about the robot axes, then position;
// the offset's; the motion block's two). `held`: the estimate is held at its prior (the
// position without estimate_translation), its sigma the prior's.
struct SigmaSource {
  const double* block = nullptr;
  int index = 0;
  bool held = false;
};

class CalibrationGraph {
 public:
  CalibrationGraph(const CalibrationProblem& problem, const CalibrationOptions& options);
  // The problem points into the graph's blocks and its carry cache: not copyable or movable.
  CalibrationGraph(const CalibrationGraph&) = delete;
  CalibrationGraph& operator=(const CalibrationGraph&) = delete;

  // Bad data in the problem (too few keyframes, stamps out of order, no accelerometer, ...).
  Status Validate() const;
  // Initial values: dead reckoning and the rig file's, or `warm`; landmarks from the first
  // observation with depth (or `warm`).
  Status InitialiseVariables(const WarmStart* warm);
  void AddParameterBlocks();
  Status AddVisualFactors();
  void AddMotionFactors();
  void AddPriors();
  Status Solve();
  // Removes the observations whose reprojection error exceeds the threshold (with their depth
  // factors) and the landmarks left under-determined, then solves again.
  Status RemoveOutliersAndResolve();
  // The solution into result(); `skip_covariance_beyond_s` > 0: no covariance when the offset
  // moved by more than that (a re-anchored pass replaces this one).
  void Extract();
  void ComputeCovariance(double skip_covariance_beyond_s);
  // Per track, the solved landmark (NaN where none).
  std::vector<std::array<double, 3>> SolvedLandmarks() const;

  CalibrationResult& result() { return result_; }

 private:
  double BlockError(const VisualObservation& o, bool depth) const;
  void RmsErrors(double* rms_px, double* rms_m) const;
  void AddDeadReckoningAndTilt(int k);
  void AddInertial(int k, double dt_s);
  void AddGyroBiasPriors();
  void AddRigAndGaugePriors();
  void RemoveUnderdeterminedLandmarks();
  // Appends the solve's iterations and Ceres's time split to result().solves.
  void RecordSolve(const std::string& stage, const ceres::Solver::Summary& summary);
  Status Finish();
  void FillParameterTable();

  const CalibrationProblem& problem_;
  const CalibrationOptions& options_;
  const int num_kf_;
  DeadReckoningTable dr_;
  double offset0_ = 0.0;       // initial offset: the keyframe variables at stamp + offset0_
  double offset_prior_ = 0.0;  // prior mean of the offset
  Eigen::Isometry3d robot_from_cam_prior_ = Eigen::Isometry3d::Identity();  // the rig file's
  Eigen::Vector3d imu_position_robot_ = Eigen::Vector3d::Zero();            // lever arm
  std::vector<double> kf_time_;  // IMU time of each keyframe's variables

  // The blocks Ceres sees, declared before the problem (which refers to them).
  std::vector<KeyframeState> keyframes_;
  std::vector<LandmarkBlock> landmarks_;
  GlobalBlocks global_;
  std::vector<VisualObservation> visual_;
  // One loss for every visual factor, kept alive here (the problem does not own it).
  std::unique_ptr<ceres::LossFunction> loss_;
  // Each keyframe's carried pose (frame k = keyframe k), shared by its visual factors; the
  // problem's evaluation callback (declared before the problem, which refers to it).
  FrameCarryCache carry_;
  std::unique_ptr<ceres::Problem> problem_graph_;
  std::shared_ptr<ceres::ParameterBlockOrdering> ordering_;
  ceres::Solver::Options solver_options_;
  // The gyro-bias priors (roll, pitch, yaw rate): at rest or the options'.
  Eigen::Vector3d gyro_bias_prior_mean_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_prior_sigma_ = Eigen::Vector3d::Zero();
  ceres::Solver::Summary summary_;  // the last solve's
  std::chrono::steady_clock::time_point solve_start_;
  std::vector<SigmaSource> sigma_sources_;  // parallel to result_.parameters
  CalibrationResult result_;
};

// One solve: the steps in order. `solved_landmarks`: if not null, receives SolvedLandmarks().
StatusOr<CalibrationResult> SolveCalibrationGraph(
    const CalibrationProblem& problem, const CalibrationOptions& options, const WarmStart* warm,
    std::vector<std::array<double, 3>>* solved_landmarks, double skip_covariance_beyond_s);

}  // namespace roughlabel::calibration::internal
