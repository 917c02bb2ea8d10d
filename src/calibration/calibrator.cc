#include "roughlabel/calibration/calibrator.h"

#include <cmath>
#include <string>
#include <utility>

#include "calibration_graph.h"
#include "roughlabel/calibration/motion_model.h"
#include "roughlabel/core/options_check.h"
#include "warm_start.h"

namespace roughlabel::calibration {

ceres::Solver::Options DefaultCalibrationSolverOptions() {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::SPARSE_SCHUR;
  o.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  o.max_num_iterations = 100;
  o.num_threads = 1;
  o.function_tolerance = 1e-8;
  o.gradient_tolerance = 1e-14;
  o.parameter_tolerance = 1e-14;
  o.minimizer_progress_to_stdout = false;
  return o;
}

namespace {

// The sigmas, scales and floors (> 0: they divide a residual, or are its floor).
// Upper bound of every sigma, rate and threshold: far beyond any meaningful setting (in metres,
// pixels, seconds or radians), so that a typo such as 1e300 is refused instead of silently
// switching a factor off.
constexpr double kMaxSetting = 1e6;

Status CheckSigmas(const CalibrationOptions& o) {
  struct Field {
    const char* name;
    double value;
  };
  for (const Field& f : {Field{"pixel_sigma_px", o.pixel_sigma_px},
                         {"depth_sigma0_m", o.depth_sigma0_m},
                         {"loss_scale", o.loss_scale},
                         {"dr_min_sigma_m", o.dr_min_sigma_m},
                         {"dr_min_sigma_rad", o.dr_min_sigma_rad},
                         {"speed_scale_sigma", o.speed_scale_sigma},
                         {"gyro_bias_sigma_radps", o.gyro_bias_sigma_radps},
                         {"max_time_offset_s", o.max_time_offset_s},
                         {"tilt_prior_sigma_rad", o.tilt_prior_sigma_rad},
                         {"tilt_min_sigma_rad", o.tilt_min_sigma_rad},
                         {"height_sigma_m", o.height_sigma_m},
                         {"tilt_bias_sigma_radps", o.tilt_bias_sigma_radps},
                         {"gyro_min_sigma_rad", o.gyro_min_sigma_rad},
                         {"rest_bias_min_sigma_radps", o.rest_bias_min_sigma_radps},
                         {"inertial_tilt_prior_sigma_rad", o.inertial_tilt_prior_sigma_rad},
                         {"ground_normal_sigma", o.ground_normal_sigma},
                         {"ground_distance_sigma_m", o.ground_distance_sigma_m},
                         {"data_determined_ratio", o.data_determined_ratio}}) {
    ROUGHLABEL_CHECK_FIELD(Positive(f.value) && f.value <= kMaxSetting, f.name, "in (0, 1e6]",
                           f.value);
  }
  return Status::Ok();
}

// Rates, growths, thresholds and margins (>= 0: 0 turns the term off).
Status CheckNonNegative(const CalibrationOptions& o) {
  struct Field {
    const char* name;
    double value;
  };
  for (const Field& f : {Field{"depth_sigma_per_m2", o.depth_sigma_per_m2},
                         {"dr_speed_sigma_mps", o.dr_speed_sigma_mps},
                         {"dr_yaw_rate_sigma_radps", o.dr_yaw_rate_sigma_radps},
                         {"min_initial_depth_m", o.min_initial_depth_m},
                         {"tilt_rate_sigma_radps", o.tilt_rate_sigma_radps},
                         {"height_sigma_per_m", o.height_sigma_per_m},
                         {"gyro_rate_sigma_radps", o.gyro_rate_sigma_radps},
                         {"rest_max_speed_mps", o.rest_max_speed_mps},
                         {"rest_margin_s", o.rest_margin_s},
                         {"reanchor_threshold_s", o.reanchor_threshold_s},
                         {"outlier_threshold_px", o.outlier_threshold_px}}) {
    ROUGHLABEL_CHECK_FIELD(InRange(f.value, 0.0, kMaxSetting), f.name, "in [0, 1e6]", f.value);
  }
  return Status::Ok();
}

}  // namespace

StatusOr<RobustLoss> ParseRobustLoss(const std::string& name) {
  if (name == "huber") return RobustLoss::kHuber;
  if (name == "cauchy") return RobustLoss::kCauchy;
  if (name == "none") return RobustLoss::kNone;
  return Status::Error("`loss` must be huber, cauchy or none, not '" + name + "'");
}

Status SetLinearSolver(const std::string& name, ceres::Solver::Options* o) {
  // Schur types only: the graph orders the landmarks first for the elimination.
  if (name == "sparse_schur") {
    o->linear_solver_type = ceres::SPARSE_SCHUR;
  } else if (name == "dense_schur") {
    o->linear_solver_type = ceres::DENSE_SCHUR;
  } else if (name == "iterative_schur") {
    o->linear_solver_type = ceres::ITERATIVE_SCHUR;
    o->preconditioner_type = ceres::SCHUR_JACOBI;
  } else {
    return Status::Error(
        "`linear_solver` must be sparse_schur, dense_schur or iterative_schur, not '" + name + "'");
  }
  return Status::Ok();
}

std::string LinearSolverName(const ceres::Solver::Options& o) {
  switch (o.linear_solver_type) {
    case ceres::DENSE_SCHUR:
      return "dense_schur";
    case ceres::ITERATIVE_SCHUR:
      return "iterative_schur";
    default:
      return "sparse_schur";
  }
}

std::string RobustLossName(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kHuber:
      return "huber";
    case RobustLoss::kCauchy:
      return "cauchy";
    case RobustLoss::kNone:
      break;
  }
  return "none";
}

Status CalibrationOptions::Check() const {
  ROUGHLABEL_RETURN_IF_ERROR(CheckSigmas(*this));
  ROUGHLABEL_RETURN_IF_ERROR(CheckNonNegative(*this));
  ROUGHLABEL_CHECK_FIELD(rest_min_samples >= 1, "rest_min_samples", ">= 1", rest_min_samples);
  if (accelerometer_factor) {
    // Only the accelerometer factor uses these (as the command always validated them).
    for (const auto& [name, value] :
         {std::pair<const char*, double>{"accel_noise_density", accel_noise_density},
          {"accel_min_sigma_velocity_mps", accel_min_sigma_velocity_mps},
          {"accel_min_sigma_position_m", accel_min_sigma_position_m},
          {"accel_bias_sigma_mps2", accel_bias_sigma_mps2}}) {
      ROUGHLABEL_CHECK_FIELD(Positive(value) && value <= kMaxSetting, name, "in (0, 1e6]", value);
    }
    ROUGHLABEL_CHECK_FIELD(InRange(accel_bias_rate_sigma_mps2, 0.0, kMaxSetting),
                           "accel_bias_rate_sigma_mps2", "in [0, 1e6]", accel_bias_rate_sigma_mps2);
    ROUGHLABEL_CHECK_FIELD(gravity_mps2 > 9.7 && gravity_mps2 < 9.9, "gravity_mps2",
                           "Earth's gravity, in (9.7, 9.9) m/s^2", gravity_mps2);
  }
  if (accelerometer_factor && !estimate_body_tilt) {
    return Status::Error(
        "`accelerometer_factor` needs `estimate_body_tilt` (the accelerometer measures gravity "
        "in the tilted body frame): for the planar model add `accelerometer_factor`=false");
  }
  // Ceres' own check accepts an infinite tolerance and any iteration count, and words its
  // message in its own terms: these two are flags. (0 iterations ends as "not converged".)
  ROUGHLABEL_CHECK_FIELD(InRange(ceres.max_num_iterations, 0, 100000), "ceres.max_num_iterations",
                         "in 0..100000", ceres.max_num_iterations);
  ROUGHLABEL_CHECK_FIELD(InRange(ceres.function_tolerance, 0.0, 1.0), "ceres.function_tolerance",
                         "in [0, 1]", ceres.function_tolerance);
  // The shared frame carry is an evaluation callback (frame_carry.h): Ceres's gradient checker
  // and inner iterations evaluate the factors without calling it.
  if (shared_frame_carry && (ceres.check_gradients || ceres.use_inner_iterations)) {
    return Status::Error(
        "`ceres.check_gradients` and `ceres.use_inner_iterations` cannot be used with "
        "`shared_frame_carry` (an evaluation callback): set `shared_frame_carry`=false");
  }
  std::string ceres_error;
  if (!ceres.IsValid(&ceres_error)) return Status::Error("`ceres`: " + ceres_error);
  return Status::Ok();
}

StatusOr<CalibrationResult> Calibrate(const CalibrationProblem& problem,
                                      const CalibrationOptions& options) {
  ROUGHLABEL_RETURN_IF_ERROR(options.Check());
  std::vector<std::array<double, 3>> landmarks;
  auto first = internal::SolveCalibrationGraph(problem, options, nullptr, &landmarks,
                                               options.reanchor_threshold_s);
  if (!first.ok()) return first;
  const double offset0 = problem.initial_rig.time_offset_s;
  const double shift = first->time_offset_s - offset0;
  if (!(options.reanchor_threshold_s > 0.0) || std::abs(shift) <= options.reanchor_threshold_s) {
    return first;
  }
  // Re-anchor: the keyframe variables move to stamp + the estimated offset, so that a frame's
  // pose is no longer carried over the coarse search's error by the within-interval model
  // (motion_model.h). The first pass's estimates, carried to the new times, start the second;
  // the priors stay.
  const CalibrationResult& r = *first;
  const internal::WarmStart warm =
      internal::CarryToSolvedOffset(problem, options, r, std::move(landmarks));
  CalibrationProblem second = problem;
  second.initial_rig.time_offset_s = first->time_offset_s;
  if (std::isnan(second.prior_time_offset_s)) second.prior_time_offset_s = offset0;
  auto out = internal::SolveCalibrationGraph(second, options, &warm, nullptr, 0.0);
  if (!out.ok()) {
    // Keep the first pass's answer rather than none, and say so.
    CalibrationResult kept = *first;
    kept.termination += " (the re-anchored second pass failed: " + out.status().message() + ")";
    kept.converged = false;
    return kept;
  }
  out->reanchored = true;
  out->first_pass_time_offset_s = first->time_offset_s;
  out->initial_reprojection_rms_px = r.initial_reprojection_rms_px;
  out->initial_depth_rms_m = r.initial_depth_rms_m;
  out->iterations += r.iterations;
  out->solve_time_s += r.solve_time_s;
  for (CalibrationResult::SolveRecord& rec : out->solves) rec.stage = "re-anchored " + rec.stage;
  out->solves.insert(out->solves.begin(), r.solves.begin(), r.solves.end());
  return out;
}

Path CorrectedTrajectory(const std::vector<MotionSample>& motion, const Path& keyframe_poses,
                         double speed_scale, double gyro_bias_radps) {
  Path out;
  if (motion.size() < 2 || keyframe_poses.empty()) return out;
  const DeadReckoningTable dr(motion);
  auto from_keyframe = [&](int k, double t) {
    return CarryPose(dr, keyframe_poses[k], t, speed_scale, gyro_bias_radps);
  };
  const int n = static_cast<int>(keyframe_poses.size());
  int k = 0;
  out.reserve(motion.size());
  for (const MotionSample& m : motion) {
    const double t = m.t_s;
    while (k + 1 < n && keyframe_poses[k + 1].t_s <= t) ++k;
    if (t < keyframe_poses.front().t_s) {
      out.push_back(from_keyframe(0, t));
    } else if (k + 1 >= n) {
      out.push_back(from_keyframe(n - 1, t));
    } else {
      const PathSample f = from_keyframe(k, t);
      const PathSample b = from_keyframe(k + 1, t);
      const double span = keyframe_poses[k + 1].t_s - keyframe_poses[k].t_s;
      const double a = span > 0 ? (t - keyframe_poses[k].t_s) / span : 0.0;
      out.push_back({t, (1 - a) * f.x_m + a * b.x_m, (1 - a) * f.y_m + a * b.y_m,
                     (1 - a) * f.theta_rad + a * b.theta_rad});
    }
  }
  return out;
}

}  // namespace roughlabel::calibration
