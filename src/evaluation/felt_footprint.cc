#include "roughlabel/evaluation/felt_footprint.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace roughlabel::evaluation {

FeltCell& FeltCell::operator+=(const FeltCell& o) {
  timed += o.timed;
  felt += o.felt;
  return *this;
}

std::optional<double> FeltCell::precision() const {
  if (timed == 0) return std::nullopt;
  return static_cast<double>(felt) / timed;
}

FeltCell FeltCounts::All() const {
  FeltCell all;
  for (const FeltCell& c : bins) all += c;
  return all;
}

bool PlanarPoseAt(const Path& path, double t_s, PathSample* pose) {
  if (path.empty() || !(t_s >= path.front().t_s) || !(t_s <= path.back().t_s)) return false;
  const auto after = std::lower_bound(path.begin(), path.end(), t_s,
                                      [](const PathSample& s, double t) { return s.t_s < t; });
  if (after == path.begin() || after->t_s == t_s) {
    *pose = *after;
    pose->t_s = t_s;
    return true;
  }
  const PathSample& a = *(after - 1);
  const PathSample& b = *after;
  const double alpha = (t_s - a.t_s) / (b.t_s - a.t_s);
  const double dtheta = std::remainder(b.theta_rad - a.theta_rad, 2.0 * M_PI);
  pose->t_s = t_s;
  pose->x_m = a.x_m + alpha * (b.x_m - a.x_m);
  pose->y_m = a.y_m + alpha * (b.y_m - a.y_m);
  pose->theta_rad = a.theta_rad + alpha * dtheta;
  return true;
}

Status AccumulateFelt(const cv::Mat& label_time_s, const cv::Mat& range_m,
                      const PinholeCamera& camera, const Eigen::Isometry3d& world_from_cam,
                      double frame_time_s, const Path& truth_path, const FeltOptions& options,
                      FeltCounts* counts) {
  if (label_time_s.type() != CV_32FC1 || range_m.type() != CV_32FC1) {
    return Status::Error("felt precision: labels_time (type " +
                         cv::typeToString(label_time_s.type()) + ") and truth/range (type " +
                         cv::typeToString(range_m.type()) +
                         ") must be single-channel float32; relabel with --write_label_time");
  }
  if (label_time_s.size() != range_m.size()) {
    return Status::Error("labels_time " + std::to_string(label_time_s.cols) + "x" +
                         std::to_string(label_time_s.rows) + " and truth/range " +
                         std::to_string(range_m.cols) + "x" + std::to_string(range_m.rows) +
                         " differ in size; label the session with its own camera");
  }
  if (!(camera.fx > 0.0) || !(camera.fy > 0.0)) {
    return Status::Error("felt precision needs the truth camera's focal lengths (truth/rig.yaml)");
  }
  // Rows share one time per painting point: the pose lookup is cached on the last time.
  float last_t = std::numeric_limits<float>::quiet_NaN();
  bool last_ok = false;
  PathSample pose;
  for (int v = 0; v < label_time_s.rows; ++v) {
    const float* t = label_time_s.ptr<float>(v);
    const float* z = range_m.ptr<float>(v);
    for (int u = 0; u < label_time_s.cols; ++u) {
      if (std::isnan(t[u])) continue;  // not labeled
      const int bin = FootprintBin(z[u]);
      if (bin < 0) {  // no truth: sky, or above the truth rows
        ++counts->unscored;
        continue;
      }
      if (!(t[u] == last_t)) {
        last_t = t[u];
        last_ok = PlanarPoseAt(truth_path, frame_time_s + static_cast<double>(t[u]), &pose);
      }
      if (!last_ok) {
        ++counts->untimed;
        continue;
      }
      const Eigen::Vector3d cam((u - camera.cx) / camera.fx * z[u],
                                (v - camera.cy) / camera.fy * z[u], z[u]);
      const Eigen::Vector3d g = world_from_cam * cam;
      const double dx = g.x() - pose.x_m, dy = g.y() - pose.y_m;
      const double c = std::cos(pose.theta_rad), s = std::sin(pose.theta_rad);
      const double along = c * dx + s * dy, lateral = -s * dx + c * dy;
      FeltCell& cell = counts->bins[bin];
      ++cell.timed;
      if (std::abs(lateral) <= options.half_width_m && std::abs(along) <= options.half_length_m) {
        ++cell.felt;
      }
    }
  }
  ++counts->images;
  return Status::Ok();
}

std::string FormatFeltTable(const FeltCounts& counts, const FeltOptions& options) {
  char line[200];
  std::snprintf(line, sizeof(line),
                "felt precision (the seen ground under the vehicle, %.2f m x %.2f m, when the "
                "label's path point was driven), %d images\n",
                2.0 * options.half_length_m, 2.0 * options.half_width_m, counts.images);
  std::string out = line;
  out += "range m   precision     timed      felt\n";
  auto row = [&](const std::string& name, const FeltCell& c) {
    const auto p = c.precision();
    char value[16];
    if (p) {
      std::snprintf(value, sizeof(value), "%6.3f", *p);
    } else {
      std::snprintf(value, sizeof(value), "     -");
    }
    std::snprintf(line, sizeof(line), "%-8s  %s    %9lld %9lld\n", name.c_str(), value,
                  static_cast<long long>(c.timed), static_cast<long long>(c.felt));
    out += line;
  };
  for (int b = 0; b < kFootprintBins; ++b) row(FootprintBinName(b), counts.bins[b]);
  row("all", counts.All());
  std::snprintf(line, sizeof(line),
                "labeled pixels whose time lies outside the true path: %lld; without truth (sky, "
                "above the truth rows): %lld\n",
                static_cast<long long>(counts.untimed), static_cast<long long>(counts.unscored));
  return out + line;
}

}  // namespace roughlabel::evaluation
