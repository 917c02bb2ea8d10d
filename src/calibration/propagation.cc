#include "roughlabel/calibration/propagation.h"

#include <glog/logging.h>

namespace roughlabel::calibration {

DeadReckoningTable::DeadReckoningTable(const std::vector<MotionSample>& motion) : motion_(motion) {
  poses_.reserve(motion.size());
  PathSample p;
  if (!motion.empty()) p.t_s = motion.front().t_s;
  for (size_t i = 0; i < motion.size(); ++i) {
    if (i > 0) {
      // Eq. 4.1 with sample i-1 driving the interval [t_{i-1}, t_i].
      const MotionSample& m = motion[i - 1];
      const double dt = motion[i].t_s - motion[i - 1].t_s;
      p.theta_rad += 0.5 * m.yaw_rate_radps * dt;
      p.x_m += m.speed_mps * std::cos(p.theta_rad) * dt;
      p.y_m += m.speed_mps * std::sin(p.theta_rad) * dt;
      p.theta_rad += 0.5 * m.yaw_rate_radps * dt;
      p.t_s = motion[i].t_s;
    }
    poses_.push_back(p);
  }
}

int DeadReckoningTable::IntervalIndex(double t_s) const {
  CHECK_GE(poses_.size(), 2u);
  const auto it = std::upper_bound(poses_.begin(), poses_.end(), t_s,
                                   [](double t, const PathSample& s) { return t < s.t_s; });
  int i = static_cast<int>(it - poses_.begin()) - 1;
  return std::clamp(i, 0, static_cast<int>(poses_.size()) - 2);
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
    m.yaw_rate_radps = (robot_from_imu_rotation * s.gyro_radps).z();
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
