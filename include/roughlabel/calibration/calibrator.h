// The calibration factor graph (SPEC §8): builds the Ceres problem from keyframes, feature
// tracks, dead reckoning and the rig priors, solves it (landmarks eliminated by the Schur
// complement, SuiteSparse), and estimates each calibration parameter's standard deviation
// with ceres::Covariance together with a verdict on whether the data or only the prior
// determined it. Pure: plain data in, plain data out.
#pragma once

#include <ceres/solver.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <string>
#include <vector>

#include "roughlabel/calibration/problem.h"
#include "roughlabel/calibration/propagation.h"
#include "roughlabel/core/rig.h"
#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"

namespace roughlabel::calibration {

enum class RobustLoss { kNone, kHuber, kCauchy };
StatusOr<RobustLoss> ParseRobustLoss(const std::string& name);  // huber | cauchy | none
std::string RobustLossName(RobustLoss loss);
// The Schur linear solver by name: sparse_schur (SuiteSparse Cholesky of the reduced camera
// system), dense_schur, iterative_schur (conjugate gradients, Schur-Jacobi preconditioner).
Status SetLinearSolver(const std::string& name, ceres::Solver::Options* o);
std::string LinearSolverName(const ceres::Solver::Options& o);

// SPARSE_SCHUR with SuiteSparse, at most 100 iterations, function tolerance 1e-8, gradient and
// parameter tolerance 1e-14 (the parameter tolerance is relative to the norm of all parameters,
// landmarks tens of metres away: small, so that the calibration blocks themselves converge),
// one thread, no progress output.
ceres::Solver::Options DefaultCalibrationSolverOptions();

struct CalibrationOptions {
  double pixel_sigma_px = 1.0;
  double depth_sigma0_m = 0.02;       // depth sigma = sigma0 + k z²
  double depth_sigma_per_m2 = 0.003;  // k (1/m)
  bool use_depth_factors = true;
  // The visual factors differentiate each frame's carried pose once per evaluation
  // (frame_carry.h) instead of once per observation: the same maths, ~4x less Jacobian time.
  // false: the all-in-one autodiff factors (visual_cost.h), the benchmark's baseline.
  bool shared_frame_carry = true;
  RobustLoss loss = RobustLoss::kHuber;
  double loss_scale = 2.0;  // in units of sigma
  // Dead-reckoning factor noise over a keyframe interval dt. Along track: the odometry's white
  // noise (CalibrationProblem::speed_noise_density * sqrt(dt)) and a slowly varying speed
  // error (wheel slip; dr_speed_sigma_mps * dt), added in quadrature. Heading: a slowly varying
  // yaw-rate error * dt. Both with floors.
  double dr_speed_sigma_mps = 0.01;
  double dr_yaw_rate_sigma_radps = 0.01;
  double dr_min_sigma_m = 0.002;
  double dr_min_sigma_rad = 0.0005;
  // false: the camera position is held at the rig file's (a 1e-6 m prior); only the rotation
  // and the time offset of the rig are estimated.
  bool estimate_translation = true;
  bool estimate_speed_scale = true;
  double speed_scale_sigma = 0.05;
  bool estimate_gyro_bias = true;
  double gyro_bias_sigma_radps = 0.01;
  double max_time_offset_s = 0.5;  // bound on |time_offset_s - prior|
  // Observations closer than this to the camera at the initial guess are left out (m).
  double min_initial_depth_m = 0.5;
  // Body tilt (parameter_blocks.h, tilt[3]): per-keyframe height, roll and pitch, chained by
  // the gyro's roll and pitch rates and held near level by a weak prior (the gauge: a tilt
  // shared by every keyframe is indistinguishable from a rig rotation, so the robot frame is
  // the body's mean attitude over the session). false: the planar model (tilt fixed at 0).
  bool estimate_body_tilt = true;
  double tilt_prior_sigma_rad = 0.05;
  double tilt_rate_sigma_radps = 0.003;  // roll/pitch increment sigma grows with dt
  double tilt_min_sigma_rad = 0.0002;
  double height_sigma_m = 0.02;         // height increment: heave between keyframes, plus
  double height_sigma_per_m = 0.02;     // the climb model's error per metre driven
  double tilt_bias_sigma_radps = 0.01;  // gyro roll/pitch-rate bias prior
  // With the body tilt: the keyframes' attitudes Rz(θ) Ry(pitch) Rx(roll) chained by the
  // gyro's integrated rotation (GyroRotationCost, exact kinematics) in place of the
  // first-order roll/pitch increments and the dead-reckoning heading. Its sigma over dt is
  // IntegratedNoiseSigma(gyro_noise_density, gyro_rate_sigma_radps, dt, gyro_min_sigma_rad):
  // the gyro's white noise plus a slowly varying rate error (the bias drifting from its
  // session-constant estimate).
  bool gyro_rotation_factor = true;
  double gyro_rate_sigma_radps = 0.0003;
  double gyro_min_sigma_rad = 0.00002;
  // Gyro-bias priors from the samples where the vehicle stands still (speed at most
  // rest_max_speed_mps for rest_margin_s on either side, at least rest_min_samples of them): mean =
  // the rate measured there, sigma = its standard error, at least rest_bias_min_sigma_radps (bias
  // drift). Without them a mean body roll or pitch looks like a roll/pitch-rate bias times the mean
  // yaw rate.
  // Off by default: it did not improve simulated sessions (docs/calibration.md).
  bool rest_bias_prior = false;
  double rest_max_speed_mps = 0.15;
  double rest_margin_s = 0.3;  // ... for this long before and after the sample
  int rest_min_samples = 100;
  double rest_bias_min_sigma_radps = 0.0003;
  // Accelerometer factor (inertial_cost.h; needs estimate_body_tilt): per-keyframe IMU
  // velocities and a session-constant accelerometer bias, with the IMU's velocity and
  // position increments between keyframes from preintegration. Over dt the velocity sigma is
  // IntegratedNoiseSigma(accel_noise_density, accel_bias_rate_sigma_mps2, dt, min) and the
  // position sigma hypot(q dt^1.5 / √3, σ_b dt² / 2) (white noise integrated twice, a bias
  // drift over the interval). With it, gravity levels the dead-reckoning frame and the level
  // prior on each keyframe's roll and pitch is loosened to inertial_tilt_prior_sigma_rad.
  bool accelerometer_factor = true;
  double accel_noise_density = 0.002;         // m/s² per √Hz (m/s^1.5), white noise
  double accel_bias_rate_sigma_mps2 = 0.002;  // the bias drifting from its constant estimate
  double accel_min_sigma_velocity_mps = 1e-4;
  double accel_min_sigma_position_m = 1e-5;
  double accel_bias_sigma_mps2 = 0.1;  // zero-mean prior on each axis
  double gravity_mps2 = 9.81;
  double inertial_tilt_prior_sigma_rad = 1.0;
  // Re-anchoring: when the solved offset differs from the initial one (the coarse search's)
  // by more than this, the problem is solved again with the keyframe variables at stamp + the
  // solved offset, started from the first pass's estimates (0: one pass). A frame's pose is
  // carried from its keyframe variable's time to its own by a within-interval model (planar
  // dead reckoning, first-order tilt, a climb along the pitch), which errs with the distance
  // driven in between; with the accelerometer's tight increments a coarse offset 8 ms off
  // put 2 cm into camera x on a simulated session (docs/calibration.md).
  double reanchor_threshold_s = 0.0005;
  bool use_ground_plane = false;
  double ground_normal_sigma = 0.01;
  double ground_distance_sigma_m = 0.02;
  // Observations whose reprojection error exceeds this after a first solve are removed and
  // the problem solved again (0 = no second pass).
  double outlier_threshold_px = 5.0;
  bool compute_covariance = true;
  // Verdict: "data" when posterior sigma < ratio * prior sigma, else "prior".
  double data_determined_ratio = 0.5;
  // The Ceres solver (DefaultCalibrationSolverOptions: sparse Schur complement with
  // SuiteSparse, landmarks eliminated first; the graph sets linear_solver_ordering).
  // num_threads also runs the covariance.
  ceres::Solver::Options ceres = DefaultCalibrationSolverOptions();

  // Every numeric field finite and in range, and the accelerometer factor only with the body
  // tilt; the message names the field in backquotes (core/options_check.h).
  Status Check() const;
};

// One calibration parameter's uncertainty and observability.
struct ParameterEstimate {
  std::string name;  // e.g. "rotation_roll_rad", "camera_z_m", "time_offset_s"
  double value = 0.0;
  double prior_sigma = 0.0;
  double posterior_sigma = std::numeric_limits<double>::quiet_NaN();
  bool data_determined = false;
};

struct CalibrationResult {
  Eigen::Isometry3d cam_from_robot = Eigen::Isometry3d::Identity();
  double time_offset_s = 0.0;
  double speed_scale = 1.0;
  double gyro_bias_radps = 0.0;
  // At the keyframe variables' IMU times: stamp + the initial (coarse) offset, where the pose
  // variables live; frames are propagated from there to stamp + final offset.
  Path keyframe_poses;
  std::vector<Eigen::Vector3d> keyframe_tilts;  // (z m, roll rad, pitch rad) per keyframe
  Eigen::Vector2d tilt_bias_radps = Eigen::Vector2d::Zero();
  // With the accelerometer factor: its bias (robot axes) and the IMU velocity per keyframe.
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> keyframe_velocities_mps;
  int rest_samples = 0;  // IMU samples at rest behind the gyro-bias priors (0: none used)
  std::vector<ParameterEstimate> parameters;  // rotation (robot axes), position, offset, ...
  // Whether the result is a re-anchored second pass (CalibrationOptions::reanchor_threshold_s)
  // and the first pass's offset. Iterations and solve time are the two passes' sums, the
  // initial RMS the first pass's, everything else the second pass's. If the second pass
  // fails, the first pass's result is returned with the failure in `termination` (and without
  // standard deviations: the first pass skips the covariance when a second one follows).
  bool reanchored = false;
  double first_pass_time_offset_s = std::numeric_limits<double>::quiet_NaN();
  bool covariance_ok = false;
  std::string covariance_message;
  // Summary, Ceres-style.
  int num_keyframes = 0;
  int num_landmarks = 0;
  int num_observations = 0;
  int num_outliers_removed = 0;
  int num_observations_skipped = 0;  // behind the camera at the initial guess
  double initial_reprojection_rms_px = 0.0;
  double final_reprojection_rms_px = 0.0;
  double initial_depth_rms_m = 0.0;
  double final_depth_rms_m = 0.0;
  int iterations = 0;
  double solve_time_s = 0.0;
  double covariance_time_s = 0.0;
  // Each ceres::Solve in order (first pass, its re-solve without outliers, the re-anchored pass
  // and its re-solve), with Ceres's own time split: where the solve time goes.
  struct SolveRecord {
    std::string stage;
    int iterations = 0;
    double total_time_s = 0.0;
    double jacobian_time_s = 0.0;       // residuals and Jacobians (the cost functions)
    double residual_time_s = 0.0;       // residuals only (line search, step evaluation)
    double linear_solver_time_s = 0.0;  // Schur elimination + SuiteSparse Cholesky
  };
  std::vector<SolveRecord> solves;
  std::string termination;  // Ceres's termination type and message
  // Ceres reported CONVERGENCE (of the pass returned; false when a re-anchored second pass
  // failed and the first pass's answer is kept).
  bool converged = false;
  std::string brief_report;
};

// Solves the factor graph (calibration_graph.h), re-anchored in a second pass when the solved
// offset moved by more than options.reanchor_threshold_s. Bad options: Check()'s error.
StatusOr<CalibrationResult> Calibrate(const CalibrationProblem& problem,
                                      const CalibrationOptions& options);

// Corrected trajectory at the IMU stamps (SPEC §4 format): between consecutive keyframes the
// dead-reckoned increments (with the estimated speed scale and yaw-rate bias) are propagated
// forward from the earlier and backward from the later keyframe and blended linearly in time,
// so the path passes through every corrected keyframe pose; before the first and after the
// last keyframe they are propagated from that keyframe.
Path CorrectedTrajectory(const std::vector<MotionSample>& motion, const Path& keyframe_poses,
                         double speed_scale, double gyro_bias_radps);

}  // namespace roughlabel::calibration
