#include "roughlabel/calibration/preintegration.h"

#include <glog/logging.h>

#include <Eigen/Geometry>

namespace roughlabel::calibration {
namespace {

Eigen::Matrix3d Exp(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// Rotation, velocity and position increments; with jacobian_ba the exact d/d(b_a).
void Integrate(const DeadReckoningTable& table, double t0_s, double t1_s, const Eigen::Vector3d& bg,
               const Eigen::Vector3d& ba, ImuPreintegration* out, bool jacobian_ba) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), p = Eigen::Vector3d::Zero();
  Eigen::Matrix3d dv_dba = Eigen::Matrix3d::Zero(), dp_dba = Eigen::Matrix3d::Zero();
  const int i0 = table.IntervalIndex(t0_s), i1 = table.IntervalIndex(t1_s);
  for (int i = i0; i <= i1; ++i) {
    const double a = i == i0 ? t0_s : table.IntervalStart(i);
    const double b = i == i1 ? t1_s : table.IntervalEnd(i);
    const double h = b - a;
    if (h <= 0.0) continue;
    const MotionSample& m = table.Interval(i);
    const Eigen::Vector3d w =
        Eigen::Vector3d(m.roll_rate_radps, m.pitch_rate_radps, m.yaw_rate_radps) - bg;
    const Eigen::Matrix3d r_mid = r * Exp(0.5 * h * w);
    const Eigen::Vector3d dv = r_mid * (m.specific_force_mps2 - ba) * h;
    p += v * h + 0.5 * dv * h;
    v += dv;
    if (jacobian_ba) {
      dp_dba += dv_dba * h - 0.5 * r_mid * h * h;
      dv_dba -= r_mid * h;
    }
    r = r * Exp(h * w);
  }
  out->delta_r = r;
  out->delta_v = v;
  out->delta_p = p;
  if (jacobian_ba) {
    out->dv_dba = dv_dba;
    out->dp_dba = dp_dba;
  }
}

}  // namespace

ImuPreintegration PreintegrateImu(const DeadReckoningTable& table, double t0_s, double t1_s,
                                  const Eigen::Vector3d& gyro_bias_radps,
                                  const Eigen::Vector3d& accel_bias_mps2) {
  CHECK_GE(t1_s, t0_s);
  CHECK(!table.empty());
  ImuPreintegration out;
  out.dt_s = t1_s - t0_s;
  Integrate(table, t0_s, t1_s, gyro_bias_radps, accel_bias_mps2, &out, true);
  constexpr double kStep = 1e-4;  // rad/s
  for (int j = 0; j < 3; ++j) {
    ImuPreintegration plus, minus;
    const Eigen::Vector3d e = kStep * Eigen::Vector3d::Unit(j);
    Integrate(table, t0_s, t1_s, gyro_bias_radps + e, accel_bias_mps2, &plus, false);
    Integrate(table, t0_s, t1_s, gyro_bias_radps - e, accel_bias_mps2, &minus, false);
    out.dv_dbg.col(j) = (plus.delta_v - minus.delta_v) / (2.0 * kStep);
    out.dp_dbg.col(j) = (plus.delta_p - minus.delta_p) / (2.0 * kStep);
  }
  return out;
}

}  // namespace roughlabel::calibration
