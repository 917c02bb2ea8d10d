#include "roughlabel/trajectory/dead_reckoning.h"

#include <algorithm>
#include <cmath>

#include "roughlabel/core/options_check.h"

namespace roughlabel::trajectory {

std::vector<double> InterpolateLinear(const std::vector<double>& t, const std::vector<double>& y,
                                      const std::vector<double>& query_t) {
  CHECK_EQ(t.size(), y.size());
  std::vector<double> out(query_t.size(), 0.0);
  if (t.empty()) return out;
  size_t j = 0;  // query stamps are usually ascending: walk forward, fall back to search
  for (size_t i = 0; i < query_t.size(); ++i) {
    const double q = query_t[i];
    if (q <= t.front()) {
      out[i] = y.front();
      continue;
    }
    if (q >= t.back()) {
      out[i] = y.back();
      continue;
    }
    if (j >= t.size() - 1 || t[j] > q) {
      j = std::upper_bound(t.begin(), t.end(), q) - t.begin() - 1;
    }
    while (j + 1 < t.size() && t[j + 1] <= q) ++j;
    // t[j] <= q < t[j+1]
    const double dt = t[j + 1] - t[j];
    const double alpha = dt > 0.0 ? (q - t[j]) / dt : 0.0;
    out[i] = y[j] + alpha * (y[j + 1] - y[j]);
  }
  return out;
}

std::vector<double> InterpolateSpeed(const std::vector<SpeedSample>& odom,
                                     const std::vector<double>& query_t) {
  std::vector<double> t(odom.size()), v(odom.size());
  for (size_t i = 0; i < odom.size(); ++i) {
    t[i] = odom[i].t_s;
    v[i] = odom[i].speed_mps;
  }
  return InterpolateLinear(t, v, query_t);
}

std::vector<double> InterpolateYawRate(const std::vector<SpeedSample>& odom,
                                       const std::vector<double>& query_t) {
  std::vector<double> t(odom.size()), w(odom.size());
  for (size_t i = 0; i < odom.size(); ++i) {
    t[i] = odom[i].t_s;
    w[i] = odom[i].yaw_rate_radps;
  }
  return InterpolateLinear(t, w, query_t);
}

StatusOr<Path> DeadReckon(const std::vector<double>& t, const std::vector<double>& speed_mps,
                          const std::vector<double>& yaw_rate_radps) {
  if (t.size() != speed_mps.size() || t.size() != yaw_rate_radps.size()) {
    return Status::Error("dead reckoning: stamps, speeds and yaw rates differ in length");
  }
  Path path;
  path.reserve(t.size());
  if (t.empty()) return path;
  PathSample p;
  p.t_s = t[0];
  path.push_back(p);
  // A non-finite speed or yaw rate is replaced by the last finite one (0 before the first),
  // so that it cannot carry NaN through the rest of the path.
  double v = 0.0, w = 0.0;
  for (size_t i = 0; i + 1 < t.size(); ++i) {
    const double dt = t[i + 1] - t[i];
    if (!std::isfinite(dt)) {
      return Status::Error("dead reckoning: stamp " + std::to_string(i + 1) +
                           " is not finite; drop the sample before dead reckoning");
    }
    if (std::isfinite(speed_mps[i])) v = speed_mps[i];
    if (std::isfinite(yaw_rate_radps[i])) w = yaw_rate_radps[i];
    if (dt < 0.0) {
      return Status::Error("dead reckoning: stamps go backwards at sample " + std::to_string(i) +
                           " (" + std::to_string(t[i]) + " s -> " + std::to_string(t[i + 1]) +
                           " s); sort the IMU samples by stamp");
    }
    // Eq. 4.1: half the rotation, the translation along the midpoint heading, the other half.
    p.theta_rad += w * dt / 2.0;
    p.x_m += v * std::cos(p.theta_rad) * dt;
    p.y_m += v * std::sin(p.theta_rad) * dt;
    p.theta_rad += w * dt / 2.0;
    p.t_s = t[i + 1];
    path.push_back(p);
  }
  return path;
}

StatusOr<Path> ResampleTrajectory(const Path& trajectory, const std::vector<double>& query_t,
                                  int* first_kept) {
  if (trajectory.size() < 2) {
    return Status::Error("trajectory has " + std::to_string(trajectory.size()) +
                         " samples; it needs at least 2");
  }
  std::vector<double> t(trajectory.size()), x(t.size()), y(t.size()), th(t.size());
  for (size_t i = 0; i < trajectory.size(); ++i) {
    if (i > 0 && !(trajectory[i].t_s > trajectory[i - 1].t_s)) {
      return Status::Error("trajectory stamps must be strictly ascending (row " +
                           std::to_string(i + 1) + ")");
    }
    t[i] = trajectory[i].t_s;
    x[i] = trajectory[i].x_m;
    y[i] = trajectory[i].y_m;
    th[i] = trajectory[i].theta_rad;
    if (i > 0) {  // unwrap
      th[i] = th[i - 1] + std::remainder(th[i] - th[i - 1], 2.0 * M_PI);
    }
  }
  std::vector<double> q;
  int first = -1;
  for (size_t i = 0; i < query_t.size(); ++i) {
    if (query_t[i] < t.front() || query_t[i] > t.back()) continue;
    if (first < 0) first = static_cast<int>(i);
    q.push_back(query_t[i]);
  }
  if (first_kept) *first_kept = first;
  const auto xi = InterpolateLinear(t, x, q);
  const auto yi = InterpolateLinear(t, y, q);
  const auto ti = InterpolateLinear(t, th, q);
  Path out(q.size());
  for (size_t i = 0; i < q.size(); ++i) out[i] = PathSample{q[i], xi[i], yi[i], ti[i]};
  return out;
}

std::string SyncModeName(SyncMode mode) { return mode == SyncMode::kIndex ? "index" : "stamp"; }

StatusOr<SyncMode> ParseSyncMode(const std::string& name) {
  if (name == "stamp") return SyncMode::kStamp;
  if (name == "index") return SyncMode::kIndex;
  return Status::Error("unknown --sync '" + name + "': use stamp or index");
}

int StartIndex(const Path& path, int frame_index, double t_cam, const SyncOptions& options) {
  if (path.empty()) return -1;
  if (options.mode == SyncMode::kIndex) {
    const long k = std::lround(frame_index / options.camera_rate_hz * options.imu_rate_hz);
    return k >= 0 && k < static_cast<long>(path.size()) ? static_cast<int>(k) : -1;
  }
  const double t = t_cam + options.time_offset_s;
  const auto it = std::lower_bound(path.begin(), path.end(), t,
                                   [](const PathSample& p, double s) { return p.t_s < s; });
  if (it == path.end()) return -1;
  double gap = it->t_s - t;
  if (it != path.begin()) gap = std::min(gap, t - std::prev(it)->t_s);
  if (gap > options.max_gap_s) return -1;
  return static_cast<int>(it - path.begin());
}

Status SyncOptions::Check() const {
  ROUGHLABEL_CHECK_FIELD(std::isfinite(time_offset_s), "time_offset_s", "finite", time_offset_s);
  return AllInRange({{"max_gap_s", max_gap_s, 0, 60, "s"},
                     {"camera_rate_hz", camera_rate_hz, 0, 10000, "Hz", true},
                     {"imu_rate_hz", imu_rate_hz, 0, 10000, "Hz", true}});
}

}  // namespace roughlabel::trajectory
