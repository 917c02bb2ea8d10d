#include "roughlabel/sim/drive.h"

#include <algorithm>
#include <cmath>

#include "roughlabel/core/options_check.h"

namespace roughlabel::sim {

DrivePlan PlanDrive(const DriveOptions& o, Rng& rng) {
  DrivePlan plan;
  plan.step_s = o.step_s;
  const size_t n = static_cast<size_t>(std::ceil((o.duration_s + o.lookahead_s) / o.step_s)) + 1;
  for (auto* v : {&plan.x_m, &plan.y_m, &plan.yaw_rad, &plan.speed_mps, &plan.accel_mps2,
                  &plan.yaw_rate_radps}) {
    v->resize(n);
  }
  double x = 0.0, y = 0.0, yaw = 0.0, v = 0.0, a = 0.0, kappa = 0.0;
  double v_target = 0.0, kappa_target = 0.0;
  double next_speed_change = o.rest_s, next_turn_change = o.rest_s;
  const double dt = o.step_s;
  for (size_t k = 0; k < n; ++k) {
    const double t = k * dt;
    if (t >= next_speed_change) {
      // A new target differing from the current one by at least a third of the range, so
      // that every hold has a clear acceleration or braking phase.
      const double range = o.max_speed_mps - o.min_speed_mps;
      double candidate = o.min_speed_mps;
      for (int tries = 0; tries < 8; ++tries) {
        candidate = rng.Uniform(o.min_speed_mps, o.max_speed_mps);
        if (std::abs(candidate - v_target) >= range / 3.0) break;
      }
      v_target = candidate;
      next_speed_change = t + rng.Uniform(o.hold_min_s, o.hold_max_s);
    }
    if (t >= next_turn_change) {
      kappa_target = rng.Bernoulli(o.straight_probability)
                         ? 0.0
                         : rng.Uniform(-o.max_curvature_per_m, o.max_curvature_per_m);
      next_turn_change = t + rng.Uniform(o.turn_min_s, o.turn_max_s);
    }
    // Speed: proportional command, clamped, through a first-order lag.
    const double a_cmd = std::clamp(2.0 * (v_target - v), -o.max_brake_mps2, o.max_accel_mps2);
    a += (a_cmd - a) * dt / o.accel_lag_s;
    // Curvature: limited by the lateral acceleration at the current speed.
    const double kappa_limit =
        std::min(o.max_curvature_per_m, o.max_lateral_accel_mps2 / std::max(v * v, 1e-6));
    const double kappa_cmd = std::clamp(kappa_target, -kappa_limit, kappa_limit);
    kappa += (kappa_cmd - kappa) * dt / o.curvature_lag_s;
    const double omega = v * kappa;
    plan.x_m[k] = x;
    plan.y_m[k] = y;
    plan.yaw_rad[k] = yaw;
    plan.speed_mps[k] = v;
    plan.accel_mps2[k] = a;
    plan.yaw_rate_radps[k] = omega;
    // Midpoint unicycle step (the dead-reckoning model of SPEC §4).
    yaw += 0.5 * omega * dt;
    x += v * std::cos(yaw) * dt;
    y += v * std::sin(yaw) * dt;
    yaw += 0.5 * omega * dt;
    v = std::max(0.0, v + a * dt);
    if (v == 0.0 && a < 0.0) a = 0.0;
  }
  return plan;
}

std::vector<PathPoint> ResamplePath(const DrivePlan& plan, double spacing_m) {
  std::vector<PathPoint> points;
  if (plan.size() == 0) return points;
  double s = 0.0, next = 0.0;
  for (size_t k = 0; k < plan.size(); ++k) {
    if (k > 0) s += std::hypot(plan.x_m[k] - plan.x_m[k - 1], plan.y_m[k] - plan.y_m[k - 1]);
    if (s >= next || k == 0) {
      points.push_back({plan.x_m[k], plan.y_m[k], plan.yaw_rad[k], s});
      next = s + spacing_m;
    }
  }
  return points;
}

Status DriveOptions::Check() const {
  ROUGHLABEL_CHECK_FIELD(Positive(duration_s) && duration_s <= 3600.0, "duration_s",
                         "in (0, 3600] s (split longer drives)", duration_s);
  ROUGHLABEL_CHECK_FIELD(InRange(rest_s, 0.0, 600.0), "rest_s", "in [0, 600] s", rest_s);
  ROUGHLABEL_CHECK_FIELD(Positive(min_speed_mps) && min_speed_mps <= 30.0, "min_speed_mps",
                         "in (0, 30] m/s (108 km/h)", min_speed_mps);
  ROUGHLABEL_CHECK_FIELD(InRange(max_speed_mps, min_speed_mps, 30.0), "max_speed_mps",
                         "between the minimum speed and 30 m/s (108 km/h)", max_speed_mps);
  // Beyond these the planner's loops and the vehicle model stop meaning anything.
  ROUGHLABEL_RETURN_IF_ERROR(
      AllInRange({{"max_accel_mps2", max_accel_mps2, 0, 20, "m/s^2", true},
                  {"max_brake_mps2", max_brake_mps2, 0, 20, "m/s^2", true},
                  {"max_curvature_per_m", max_curvature_per_m, 0, 1, "1/m", true},
                  {"step_s", step_s, 0, 0.01, "s", true},
                  {"max_lateral_accel_mps2", max_lateral_accel_mps2, 0, 20, "m/s^2", true}}));
  return AllInRange({{"lookahead_s", lookahead_s, 0, 600, "s"},
                     {"hold_min_s", hold_min_s, 0, 600, "s"},
                     {"hold_max_s", hold_max_s, hold_min_s, 600, "s"},
                     {"accel_lag_s", accel_lag_s, 0, 60, "s"},
                     {"turn_min_s", turn_min_s, 0, 600, "s"},
                     {"turn_max_s", turn_max_s, turn_min_s, 600, "s"},
                     {"straight_probability", straight_probability, 0, 1, ""},
                     {"curvature_lag_s", curvature_lag_s, 0, 60, "s"}});
}

}  // namespace roughlabel::sim
