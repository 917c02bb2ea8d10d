// CalibrationGraph's solve, outlier removal, extraction and covariance (calibration_graph.h).
#include <ceres/covariance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "calibration_graph.h"
#include "roughlabel/calibration/cost_functions.h"

namespace roughlabel::calibration::internal {
namespace {

// `x` with `digits` significant decimal digits. The covariance's last digits differ between
// runs of one session (about 1e-14 relative; the sparse QR's BLAS kernels sum in an order that
// follows the buffers' alignment): a standard deviation with 6 digits is the same every run,
// and no one reads a sigma to 15 digits.
double RoundToSignificant(double x, int digits) {
  if (!std::isfinite(x) || x == 0.0) return x;
  const double scale = std::pow(10.0, digits - 1 - std::floor(std::log10(std::fabs(x))));
  return std::round(x * scale) / scale;
}

double Seconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

double Sigma(double variance) { return std::sqrt(std::max(0.0, variance)); }

}  // namespace

// Un-whitened error (px or m) of an observation's reprojection or depth factor.
double CalibrationGraph::BlockError(const VisualObservation& o, bool depth) const {
  double res[2] = {0, 0};
  const ceres::CostFunction* cost = depth ? o.depth : o.reprojection;
  if (!cost->Evaluate(o.params.data(), res, nullptr)) return 1e9;
  if (depth) return std::abs(res[0]) * o.depth_sigma_m;
  return std::sqrt(res[0] * res[0] + res[1] * res[1]) * options_.pixel_sigma_px;
}

void CalibrationGraph::RmsErrors(double* rms_px, double* rms_m) const {
  double sp = 0, sm = 0;
  int np = 0, nm = 0;
  for (const VisualObservation& o : visual_) {
    if (o.reprojection_id != nullptr) {
      const double e = BlockError(o, false);
      sp += e * e;
      ++np;
    }
    if (o.depth_id != nullptr) {
      const double e = BlockError(o, true);
      sm += e * e;
      ++nm;
    }
  }
  *rms_px = np > 0 ? std::sqrt(sp / np) : 0.0;
  *rms_m = nm > 0 ? std::sqrt(sm / nm) : 0.0;
}

void CalibrationGraph::RecordSolve(const std::string& stage,
                                   const ceres::Solver::Summary& summary) {
  CalibrationResult::SolveRecord r;
  r.stage = stage;
  r.iterations = static_cast<int>(summary.iterations.size());
  r.total_time_s = summary.total_time_in_seconds;
  r.jacobian_time_s = summary.jacobian_evaluation_time_in_seconds;
  r.residual_time_s = summary.residual_evaluation_time_in_seconds;
  r.linear_solver_time_s = summary.linear_solver_time_in_seconds;
  result_.solves.push_back(r);
}

// Landmarks first in the elimination order (the Schur complement), every other block after.
Status CalibrationGraph::Solve() {
  result_.num_keyframes = num_kf_;
  result_.num_landmarks = static_cast<int>(std::count_if(
      landmarks_.begin(), landmarks_.end(), [](const LandmarkBlock& l) { return l.used; }));
  carry_.Update(false);  // the costs are evaluated outside the solver below
  RmsErrors(&result_.initial_reprojection_rms_px, &result_.initial_depth_rms_m);
  ordering_ = std::make_shared<ceres::ParameterBlockOrdering>();
  for (LandmarkBlock& l : landmarks_) {
    if (l.used) ordering_->AddElementToGroup(l.position.data(), 0);
  }
  for (KeyframeState& kf : keyframes_) ordering_->AddElementToGroup(kf.pose.data(), 1);
  for (KeyframeState& kf : keyframes_) ordering_->AddElementToGroup(kf.tilt.data(), 1);
  ordering_->AddElementToGroup(global_.tilt_bias.data(), 1);
  if (options_.accelerometer_factor) {
    for (KeyframeState& kf : keyframes_) ordering_->AddElementToGroup(kf.velocity.data(), 1);
    ordering_->AddElementToGroup(global_.accel_bias.data(), 1);
  }
  ordering_->AddElementToGroup(global_.rig.data(), 1);
  ordering_->AddElementToGroup(&global_.offset, 1);
  ordering_->AddElementToGroup(global_.motion.data(), 1);
  solver_options_.linear_solver_ordering = ordering_;

  solve_start_ = std::chrono::steady_clock::now();
  ceres::Solve(solver_options_, problem_graph_.get(), &summary_);
  result_.iterations = static_cast<int>(summary_.iterations.size());
  RecordSolve("solve", summary_);
  if (!summary_.IsSolutionUsable()) {
    return Status::Error("the calibration solve failed (" + summary_.message +
                         "): check the rig's initial extrinsics and the session's data");
  }
  return Status::Ok();
}

Status CalibrationGraph::RemoveOutliersAndResolve() {
  if (options_.outlier_threshold_px > 0) {
    carry_.Update(false);  // at the solution (the solver's last point may be a rejected step)
    ceres::Problem& pb = *problem_graph_;
    int removed = 0;
    for (VisualObservation& o : visual_) {
      if (o.reprojection_id == nullptr) continue;
      if (BlockError(o, false) > options_.outlier_threshold_px) {
        pb.RemoveResidualBlock(o.reprojection_id);
        o.reprojection_id = nullptr;
        ++removed;
      }
    }
    // A depth factor goes with its reprojection factor (removed after them, in order).
    for (VisualObservation& o : visual_) {
      if (o.reprojection_id == nullptr && o.depth_id != nullptr) {
        pb.RemoveResidualBlock(o.depth_id);
        o.depth_id = nullptr;
      }
    }
    result_.num_outliers_removed = removed;
    if (removed > 0) {
      RemoveUnderdeterminedLandmarks();
      ceres::Solver::Summary second;
      ceres::Solve(solver_options_, &pb, &second);
      result_.iterations += static_cast<int>(second.iterations.size());
      RecordSolve("without outliers", second);
      summary_ = second;
    }
  }
  return Finish();
}

// A landmark left with fewer than two reprojection factors is not determined (rank
// deficiency): it goes with its remaining factors.
void CalibrationGraph::RemoveUnderdeterminedLandmarks() {
  ceres::Problem& pb = *problem_graph_;
  std::vector<int> reprojections(landmarks_.size(), 0);
  for (const VisualObservation& o : visual_) {
    if (o.reprojection_id != nullptr) ++reprojections[o.landmark];
  }
  for (VisualObservation& o : visual_) {
    if (reprojections[o.landmark] >= 2) continue;
    for (ceres::ResidualBlockId* id : {&o.reprojection_id, &o.depth_id}) {
      if (*id != nullptr) pb.RemoveResidualBlock(*id);
      *id = nullptr;
    }
  }
  for (size_t l = 0; l < landmarks_.size(); ++l) {
    if (landmarks_[l].used && reprojections[l] < 2) {
      ordering_->Remove(landmarks_[l].position.data());
      pb.RemoveParameterBlock(landmarks_[l].position.data());
      landmarks_[l].used = false;
    }
  }
}

Status CalibrationGraph::Finish() {
  result_.solve_time_s = Seconds(solve_start_);
  result_.termination = ceres::TerminationTypeToString(summary_.termination_type) +
                        std::string(": ") + summary_.message;
  result_.brief_report = summary_.BriefReport();
  result_.converged = summary_.termination_type == ceres::CONVERGENCE;
  if (summary_.termination_type == ceres::FAILURE || !summary_.IsSolutionUsable()) {
    return Status::Error("the calibration solve failed (" + result_.termination +
                         "): check the rig's initial extrinsics and the session's data");
  }
  carry_.Update(false);
  RmsErrors(&result_.final_reprojection_rms_px, &result_.final_depth_rms_m);
  result_.num_landmarks = static_cast<int>(std::count_if(
      landmarks_.begin(), landmarks_.end(), [](const LandmarkBlock& l) { return l.used; }));
  return Status::Ok();
}

void CalibrationGraph::Extract() {
  result_.cam_from_robot = global_.rig.RobotFromCam().inverse();
  result_.time_offset_s = global_.offset;
  result_.speed_scale = global_.motion.speed_scale();
  result_.gyro_bias_radps = global_.motion.yaw_rate_bias_radps();
  for (int k = 0; k < num_kf_; ++k) {
    const KeyframeState& kf = keyframes_[k];
    result_.keyframe_poses.push_back(
        {kf_time_[k], kf.pose[kPoseX], kf.pose[kPoseY], kf.pose[kPoseTheta]});
    result_.keyframe_tilts.emplace_back(kf.tilt[kTiltZ], kf.tilt[kTiltRoll], kf.tilt[kTiltPitch]);
  }
  result_.tilt_bias_radps = Eigen::Vector2d(global_.tilt_bias[0], global_.tilt_bias[1]);
  if (options_.accelerometer_factor) {
    const auto& b = global_.accel_bias;
    result_.accel_bias_mps2 = Eigen::Vector3d(b[0], b[1], b[2]);
    for (const KeyframeState& kf : keyframes_) {
      result_.keyframe_velocities_mps.emplace_back(kf.velocity[0], kf.velocity[1], kf.velocity[2]);
    }
  }
  FillParameterTable();
}

// The calibration parameters with their priors, and where each one's posterior sigma comes
// from: the rotation change from the rig file's (robot axes), the camera position, the time
// offset, and the motion block's estimated elements.
void CalibrationGraph::FillParameterTable() {
  const Rig& rig0 = problem_.initial_rig;
  const Eigen::Quaterniond q0(robot_from_cam_prior_.rotation());
  const Eigen::AngleAxisd change(global_.rig.Rotation() * q0.conjugate());
  const Eigen::Vector3d rot_change = change.angle() * change.axis();
  const double* rig = global_.rig.values.data();
  const double* motion = global_.motion.values.data();
  auto add = [&](const char* name, double value, double prior_sigma, const double* block, int index,
                 bool held) {
    result_.parameters.push_back({name, value, prior_sigma});
    sigma_sources_.push_back({block, index, held});
  };
  const char* rot_names[3] = {"rotation_roll_rad", "rotation_pitch_rad", "rotation_yaw_rad"};
  const char* pos_names[3] = {"camera_x_m", "camera_y_m", "camera_z_m"};
  for (int i = 0; i < 3; ++i)
    add(rot_names[i], rot_change[i], rig0.sigmas.rotation_rad, rig, i, false);
  for (int i = 0; i < 3; ++i) {
    add(pos_names[i], rig[kRigPosition + i], rig0.sigmas.translation_m, rig, 3 + i,
        !options_.estimate_translation);
  }
  add("time_offset_s", global_.offset, rig0.sigmas.time_offset_s, &global_.offset, 0, false);
  if (options_.estimate_speed_scale) {
    add("speed_scale", motion[kSpeedScale], options_.speed_scale_sigma, motion, kSpeedScale, false);
  }
  if (options_.estimate_gyro_bias) {
    add("gyro_bias_radps", motion[kYawRateBias], gyro_bias_prior_sigma_.z(), motion, kYawRateBias,
        false);
  }
}

void CalibrationGraph::ComputeCovariance(double skip_covariance_beyond_s) {
  if (!options_.compute_covariance) return;
  if (skip_covariance_beyond_s > 0.0 &&
      std::abs(global_.offset - offset0_) > skip_covariance_beyond_s) {
    result_.covariance_message = "skipped: the offset moved, a re-anchored pass follows";
    return;
  }
  ceres::Problem& pb = *problem_graph_;
  double* rig = global_.rig.data();
  double* motion = global_.motion.data();
  const auto t_cov = std::chrono::steady_clock::now();
  std::vector<std::pair<const double*, const double*>> blocks = {
      {rig, rig}, {&global_.offset, &global_.offset}};
  const bool motion_free = options_.estimate_speed_scale || options_.estimate_gyro_bias;
  if (motion_free) blocks.push_back({motion, motion});
  // Sparse QR first (fast on the full problem); when it reports rank deficiency, dense SVD
  // with the small singular values dropped (survives rank deficiency) if the problem is
  // small enough for a dense decomposition.
  ceres::Covariance::Options co;
  co.num_threads = solver_options_.num_threads;
  co.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  co.algorithm_type = ceres::SPARSE_QR;
  auto covariance = std::make_unique<ceres::Covariance>(co);
  bool ok = covariance->Compute(blocks, &pb);
  std::string method = "SPARSE_QR";
  if (!ok && pb.NumParameters() <= 3000) {
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;
    co.min_reciprocal_condition_number = 1e-14;
    covariance = std::make_unique<ceres::Covariance>(co);
    ok = covariance->Compute(blocks, &pb);
    method = "DENSE_SVD";
  }
  result_.covariance_time_s = Seconds(t_cov);
  result_.covariance_ok = ok;
  if (!ok) {
    result_.covariance_message =
        "ceres::Covariance failed (rank-deficient and too large for dense SVD): standard "
        "deviations are unknown";
    return;
  }
  result_.covariance_message = "ceres::Covariance " + method;
  // Each block's marginal sigmas. Heap buffers sized for the ambient dimension (7x7), of which
  // the tangent (6x6) is used.
  std::map<const double*, std::vector<double>> sigmas;
  std::vector<double> c_rig(kRigSize * kRigSize, 0.0), c_off(4, 0.0), c_m(9, 0.0);
  covariance->GetCovarianceBlockInTangentSpace(rig, rig, c_rig.data());
  const std::array<double, 6> rig_sigma = RigSigmasFromTangentCovariance(c_rig.data());
  sigmas[rig].assign(rig_sigma.begin(), rig_sigma.end());
  covariance->GetCovarianceBlock(&global_.offset, &global_.offset, c_off.data());
  sigmas[&global_.offset] = {Sigma(c_off[0])};
  if (motion_free) {
    covariance->GetCovarianceBlock(motion, motion, c_m.data());
    sigmas[motion] = {Sigma(c_m[0]), Sigma(c_m[kMotionSize + 1])};
  }
  for (size_t i = 0; i < result_.parameters.size(); ++i) {
    ParameterEstimate& p = result_.parameters[i];
    const SigmaSource& source = sigma_sources_[i];
    p.posterior_sigma = RoundToSignificant(sigmas.at(source.block)[source.index], 6);
    p.data_determined = p.posterior_sigma < options_.data_determined_ratio * p.prior_sigma;
    if (source.held) {
      p.posterior_sigma = p.prior_sigma;  // held at the rig file's value
      p.data_determined = false;
    }
  }
}

std::vector<std::array<double, 3>> CalibrationGraph::SolvedLandmarks() const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::array<double, 3>> out(problem_.tracks.size(), {nan, nan, nan});
  for (const LandmarkBlock& l : landmarks_) {
    if (l.used) out[l.track] = l.position;
  }
  return out;
}

StatusOr<CalibrationResult> SolveCalibrationGraph(
    const CalibrationProblem& problem, const CalibrationOptions& options, const WarmStart* warm,
    std::vector<std::array<double, 3>>* solved_landmarks, double skip_covariance_beyond_s) {
  CalibrationGraph graph(problem, options);
  ROUGHLABEL_RETURN_IF_ERROR(graph.Validate());
  ROUGHLABEL_RETURN_IF_ERROR(graph.InitialiseVariables(warm));
  graph.AddParameterBlocks();
  ROUGHLABEL_RETURN_IF_ERROR(graph.AddVisualFactors());
  graph.AddMotionFactors();
  graph.AddPriors();
  ROUGHLABEL_RETURN_IF_ERROR(graph.Solve());
  ROUGHLABEL_RETURN_IF_ERROR(graph.RemoveOutliersAndResolve());
  graph.Extract();
  graph.ComputeCovariance(skip_covariance_beyond_s);
  if (solved_landmarks != nullptr) *solved_landmarks = graph.SolvedLandmarks();
  return std::move(graph.result());
}

}  // namespace roughlabel::calibration::internal
