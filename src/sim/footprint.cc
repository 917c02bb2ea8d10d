#include "roughlabel/sim/footprint.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "roughlabel/core/parallel.h"

namespace roughlabel::sim {

double PointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  if (length2 <= 0.0) return (p - a).norm();
  const double s = std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
  return (p - (a + s * ab)).norm();
}

CentrelineDistance::CentrelineDistance(const std::vector<Eigen::Vector2d>& points, double cell_m,
                                       double max_distance_m, double min_spacing_m)
    : cell_m_(cell_m), max_distance_m_(max_distance_m) {
  CHECK(!points.empty());
  CHECK_GT(cell_m, 0.0);
  CHECK_GT(max_distance_m, 0.0);
  CHECK_GT(min_spacing_m, 0.0);
  points_.push_back(points.front());
  for (size_t i = 1; i < points.size(); ++i) {
    if ((points[i] - points_.back()).norm() >= min_spacing_m) points_.push_back(points[i]);
  }
  if ((points.back() - points_.back()).norm() > 0.0) points_.push_back(points.back());
  if (points_.size() == 1) points_.push_back(points_.front());  // one degenerate segment
}

const std::vector<int>& CentrelineDistance::Candidates(int64_t ix, int64_t iy) {
  const uint64_t key =
      (static_cast<uint64_t>(ix) << 32) ^ (static_cast<uint64_t>(iy) & 0xffffffffu);
  const auto found = cells_.find(key);
  if (found != cells_.end()) return found->second;
  const Eigen::Vector2d centre((ix + 0.5) * cell_m_, (iy + 0.5) * cell_m_);
  const int segments = static_cast<int>(points_.size()) - 1;
  std::vector<double> distance(segments);
  double nearest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < segments; ++i) {
    distance[i] = PointSegmentDistance(centre, points_[i], points_[i + 1]);
    nearest = std::min(nearest, distance[i]);
  }
  // Every point q of the cell is within diagonal/2 of the centre c, so its nearest segment s*
  // has |c s*| <= d(q) + diagonal/2 <= D(c) + diagonal.
  const double diagonal = cell_m_ * std::sqrt(2.0);
  std::vector<int> candidates;
  if (nearest - 0.5 * diagonal <= max_distance_m_) {
    for (int i = 0; i < segments; ++i) {
      if (distance[i] <= nearest + diagonal) candidates.push_back(i);
    }
  }
  return cells_.emplace(key, std::move(candidates)).first->second;
}

double CentrelineDistance::Distance(double x_m, double y_m) {
  const std::vector<int>& candidates = Candidates(static_cast<int64_t>(std::floor(x_m / cell_m_)),
                                                  static_cast<int64_t>(std::floor(y_m / cell_m_)));
  const Eigen::Vector2d p(x_m, y_m);
  double best = std::numeric_limits<double>::infinity();
  for (int i : candidates)
    best = std::min(best, PointSegmentDistance(p, points_[i], points_[i + 1]));
  return best <= max_distance_m_ ? best : std::numeric_limits<double>::infinity();
}

FootprintImages FootprintTruth(const cv::Mat& true_depth, const PinholeCamera& K,
                               const Eigen::Isometry3d& world_from_cam, int label_rows,
                               std::vector<CentrelineDistance>* centrelines) {
  CHECK_EQ(true_depth.type(), CV_32FC1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  FootprintImages out;
  out.distance_m.create(true_depth.size(), CV_32FC1);
  out.range_m.create(true_depth.size(), CV_32FC1);
  std::fill_n(out.distance_m.ptr<float>(0), out.distance_m.total(), nan);
  std::fill_n(out.range_m.ptr<float>(0), out.range_m.total(), nan);
  auto quantise = [](double v) {
    return std::isfinite(v)
               ? static_cast<float>(std::round(v / kFootprintQuantumM) * kFootprintQuantumM)
               : static_cast<float>(v);
  };
  const int first_row = std::max(0, true_depth.rows - label_rows);
  CHECK(!centrelines->empty());
  const size_t rows = static_cast<size_t>(true_depth.rows - first_row);
  ParallelFor(
      rows, static_cast<int>(centrelines->size()), 8, [&](int worker, size_t begin, size_t end) {
        CentrelineDistance* centreline = &(*centrelines)[worker];
        for (int v = first_row + static_cast<int>(begin); v < first_row + static_cast<int>(end);
             ++v) {
          const float* depth = true_depth.ptr<float>(v);
          float* distance = out.distance_m.ptr<float>(v);
          float* range = out.range_m.ptr<float>(v);
          for (int u = 0; u < true_depth.cols; ++u) {
            const double z = depth[u];
            if (!std::isfinite(z)) continue;
            const Eigen::Vector3d p =
                world_from_cam * Eigen::Vector3d((u - K.cx) * z / K.fx, (v - K.cy) * z / K.fy, z);
            distance[u] = quantise(centreline->Distance(p.x(), p.y()));
            range[u] = quantise(z);
          }
        }
      });
  return out;
}

}  // namespace roughlabel::sim
