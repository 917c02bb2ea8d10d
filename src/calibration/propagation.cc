#include "roughlabel/calibration/propagation.h"

#include <glog/logging.h>

#include <limits>

namespace roughlabel::calibration {

DeadReckoningTable::DeadReckoningTable(const std::vector<MotionSample>& motion) : motion_(motion) {
  interval_ = motion;
  for (size_t i = 0; i + 1 < motion.size(); ++i) {
    const MotionSample &a = motion[i], &b = motion[i + 1];
    MotionSample& m = interval_[i];
    m.speed_mps = 0.5 * (a.speed_mps + b.speed_mps);
    m.yaw_rate_radps = 0.5 * (a.yaw_rate_radps + b.yaw_rate_radps);
    m.roll_rate_radps = 0.5 * (a.roll_rate_radps + b.roll_rate_radps);
    m.pitch_rate_radps = 0.5 * (a.pitch_rate_radps + b.pitch_rate_radps);
    m.specific_force_mps2 = 0.5 * (a.specific_force_mps2 + b.specific_force_mps2);
  }
  poses_.reserve(motion.size());
  gyro_integral_.reserve(motion.size());
  Eigen::Vector3d integral = Eigen::Vector3d::Zero();
  PathSample p;
  if (!motion.empty()) p.t_s = motion.front().t_s;
  for (size_t i = 0; i < motion.size(); ++i) {
    if (i > 0) {
      // Eq. 4.1 over [t_{i-1}, t_i] with the interval's (trapezoid) speed and rates.
      const MotionSample& m = interval_[i - 1];
      const double dt = motion[i].t_s - motion[i - 1].t_s;
      p.theta_rad += 0.5 * m.yaw_rate_radps * dt;
      p.x_m += m.speed_mps * std::cos(p.theta_rad) * dt;
      p.y_m += m.speed_mps * std::sin(p.theta_rad) * dt;
      p.theta_rad += 0.5 * m.yaw_rate_radps * dt;
      p.t_s = motion[i].t_s;
      integral += dt * Eigen::Vector3d(m.roll_rate_radps, m.pitch_rate_radps, m.yaw_rate_radps);
    }
    poses_.push_back(p);
    gyro_integral_.push_back(integral);
  }
}

int DeadReckoningTable::IntervalIndex(double t_s) const {
  CHECK_GE(poses_.size(), 2u);
  const auto it = std::upper_bound(poses_.begin(), poses_.end(), t_s,
                                   [](double t, const PathSample& s) { return t < s.t_s; });
  int i = static_cast<int>(it - poses_.begin()) - 1;
  return std::clamp(i, 0, static_cast<int>(poses_.size()) - 2);
}

std::optional<RestGyroBias> EstimateRestGyroBias(const std::vector<MotionSample>& motion,
                                                 double max_speed_mps, int min_samples,
                                                 double margin_s) {
  // Time since the previous and until the next moving sample: a sample is at rest only when
  // the vehicle stands still for margin_s on either side (the body pitches as it starts).
  const size_t count = motion.size();
  const double inf = std::numeric_limits<double>::infinity();
  auto moving = [&](size_t i) { return std::abs(motion[i].speed_mps) > max_speed_mps; };
  std::vector<double> since(count, inf), until(count, inf);
  for (size_t i = 0; i < count; ++i) {
    if (moving(i)) {
      since[i] = 0.0;
    } else if (i > 0) {
      since[i] = since[i - 1] + (motion[i].t_s - motion[i - 1].t_s);
    }
  }
  for (size_t i = count; i-- > 0;) {
    if (moving(i)) {
      until[i] = 0.0;
    } else if (i + 1 < count) {
      until[i] = until[i + 1] + (motion[i + 1].t_s - motion[i].t_s);
    }
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  int n = 0;
  for (size_t i = 0; i < count; ++i) {
    const MotionSample& m = motion[i];
    if (std::min(since[i], until[i]) <= margin_s) continue;
    const Eigen::Vector3d w(m.roll_rate_radps, m.pitch_rate_radps, m.yaw_rate_radps);
    sum += w;
    sum2 += w.cwiseProduct(w);
    ++n;
  }
  if (n < std::max(2, min_samples)) return std::nullopt;
  RestGyroBias b;
  b.samples = n;
  b.rate_radps = sum / n;
  const Eigen::Vector3d var = (sum2 / n - b.rate_radps.cwiseProduct(b.rate_radps)).cwiseMax(0.0);
  b.sigma_radps = (var / n).cwiseSqrt();
  return b;
}

Eigen::Quaterniond DeadReckoningTable::GyroRotation(double t0_s, double t1_s) const {
  CHECK_GE(t1_s, t0_s);
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const int i0 = IntervalIndex(t0_s), i1 = IntervalIndex(t1_s);
  for (int i = i0; i <= i1; ++i) {
    const double a = i == i0 ? t0_s : poses_[i].t_s;
    const double b = i == i1 ? t1_s : poses_[i + 1].t_s;
    const MotionSample& m = interval_[i];
    const Eigen::Vector3d w(m.roll_rate_radps, m.pitch_rate_radps, m.yaw_rate_radps);
    const double angle = w.norm() * (b - a);
    if (angle > 0.0) q = q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, w.normalized()));
  }
  return q.normalized();
}

std::vector<MotionSample> MotionFromSensors(const std::vector<ImuSample>& imu,
                                            const std::vector<SpeedSample>& speed,
                                            const Eigen::Matrix3d& robot_from_imu_rotation) {
  std::vector<MotionSample> out;
  out.reserve(imu.size());
  size_t j = 0;
  for (const ImuSample& s : imu) {
    MotionSample m;
    m.t_s = s.t_s;
    const Eigen::Vector3d w = robot_from_imu_rotation * s.gyro_radps;
    m.roll_rate_radps = w.x();
    m.pitch_rate_radps = w.y();
    m.yaw_rate_radps = w.z();
    m.specific_force_mps2 = robot_from_imu_rotation * s.accel_mps2;
    if (!speed.empty()) {
      while (j + 1 < speed.size() && speed[j + 1].t_s <= s.t_s) ++j;
      if (s.t_s <= speed.front().t_s) {
        m.speed_mps = speed.front().speed_mps;
      } else if (j + 1 >= speed.size()) {
        m.speed_mps = speed.back().speed_mps;
      } else {
        const double t0 = speed[j].t_s, t1 = speed[j + 1].t_s;
        const double a = t1 > t0 ? (s.t_s - t0) / (t1 - t0) : 0.0;
        m.speed_mps = (1.0 - a) * speed[j].speed_mps + a * speed[j + 1].speed_mps;
      }
    }
    out.push_back(m);
  }
  return out;
}

}  // namespace roughlabel::calibration
