#include "roughlabel/calibration/ground_plane.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "roughlabel/core/options_check.h"

namespace roughlabel::calibration {

Status GroundPlaneOptions::Check() const {
  ROUGHLABEL_CHECK_FIELD(bottom_fraction > 0.0 && bottom_fraction <= 1.0, "bottom_fraction",
                         "in (0, 1]", bottom_fraction);
  ROUGHLABEL_CHECK_FIELD(stride_px >= 1, "stride_px", ">= 1", stride_px);
  ROUGHLABEL_CHECK_FIELD(iterations >= 1, "iterations", ">= 1", iterations);
  ROUGHLABEL_CHECK_FIELD(Positive(inlier_threshold_m), "inlier_threshold_m", "> 0",
                         inlier_threshold_m);
  ROUGHLABEL_CHECK_FIELD(InRange(min_inlier_fraction, 0.0, 1.0), "min_inlier_fraction", "in [0, 1]",
                         min_inlier_fraction);
  ROUGHLABEL_CHECK_FIELD(min_points >= 3, "min_points", ">= 3", min_points);
  return Status::Ok();
}

std::optional<GroundPlaneMeasurement> FitGroundPlane(const cv::Mat& depth,
                                                     const PinholeCamera& camera,
                                                     const GroundPlaneOptions& o) {
  if (depth.empty() || depth.type() != CV_32FC1) return std::nullopt;
  std::vector<Eigen::Vector3d> pts;
  const int v0 = static_cast<int>(depth.rows * (1.0 - o.bottom_fraction));
  for (int v = std::max(0, v0); v < depth.rows; v += o.stride_px) {
    for (int u = 0; u < depth.cols; u += o.stride_px) {
      const float z = depth.at<float>(v, u);
      if (!std::isfinite(z) || z <= 0) continue;
      pts.emplace_back((u - camera.cx) / camera.fx * z, (v - camera.cy) / camera.fy * z, z);
    }
  }
  if (static_cast<int>(pts.size()) < o.min_points) return std::nullopt;
  std::mt19937_64 gen(o.seed);
  Eigen::Vector3d best_n(0, -1, 0);
  double best_d = 0;
  int best_count = 0;
  for (int it = 0; it < o.iterations; ++it) {
    const Eigen::Vector3d& a = pts[gen() % pts.size()];
    const Eigen::Vector3d& b = pts[gen() % pts.size()];
    const Eigen::Vector3d& c = pts[gen() % pts.size()];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-9) continue;
    n.normalize();
    const double d = -n.dot(a);
    int count = 0;
    for (const Eigen::Vector3d& p : pts) count += std::abs(n.dot(p) + d) < o.inlier_threshold_m;
    if (count > best_count) {
      best_count = count;
      best_n = n;
      best_d = d;
    }
  }
  if (best_count < o.min_inlier_fraction * pts.size()) return std::nullopt;
  // Least squares on the inliers: centroid and smallest-eigenvalue eigenvector.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int n_in = 0;
  for (const Eigen::Vector3d& p : pts) {
    if (std::abs(best_n.dot(p) + best_d) < o.inlier_threshold_m) {
      mean += p;
      ++n_in;
    }
  }
  mean /= n_in;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : pts) {
    if (std::abs(best_n.dot(p) + best_d) < o.inlier_threshold_m) {
      cov += (p - mean) * (p - mean).transpose();
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  Eigen::Vector3d n = es.eigenvectors().col(0);
  double d = -n.dot(mean);
  if (d < 0) {
    n = -n;
    d = -d;
  }
  GroundPlaneMeasurement g;
  g.normal_cam = n;
  g.distance_m = d;
  return g;
}

}  // namespace roughlabel::calibration
