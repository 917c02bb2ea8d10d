// Point-to-plane roughness (thesis §3.2, SPEC §7).
//
// For a query point q the neighbourhood is every cloud point p (other than q itself, unless
// `include_query`) with |p - q|^2 <= r^2, r = `radius_m` (eq. 3.6, inclusive). The plane goes
// through the neighbours' centroid (eq. 3.7) with the normal of the smallest eigenvalue of their
// covariance (eq. 3.8). Roughness is then (`mode`):
//   kAbs  |n . (q - c)|                       (eq. 3.9, CloudCompare's "Roughness")
//   kMax  max over the neighbours |n . (p - c)| (eq. 3.10)
//   kMean mean over the neighbours |n . (p - c)| (eq. 3.11)
// No value (NaN) with fewer than 3 neighbourhood points or a degenerate neighbourhood (all
// points on one line: the plane is not defined).
//
// Computation is exact (double precision, within 1e-6 m of a brute-force reference; see
// docs/pointcloud.md for the technique: per-cell moments with exact bounding-box tests).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "roughlabel/core/camera.h"
#include "roughlabel/core/status.h"

namespace roughlabel::pointcloud {

enum class P2PMode { kAbs, kMax, kMean };

struct RoughnessOptions {
  double radius_m = 0.2;         // kernel radius r_k (eq. 3.6); thesis §3.2.3 picks 0.2 m
  P2PMode mode = P2PMode::kAbs;  // eq. 3.9 / 3.10 / 3.11
  bool include_query = false;    // true: q belongs to its own neighbourhood (thesis eq. 3.6)
  int num_threads = 1;           // worker threads; 0 = all cores

  // radius_m finite and > 0, num_threads >= 0.
  Status Check() const;
};

// Back-projection of pixel (u, v) with depth z (eq. 3.1-3.2): x = (u - cx) z / fx,
// y = (v - cy) z / fy.
inline Eigen::Vector3d BackProject(int u, int v, double z, const PinholeCamera& K) {
  return Eigen::Vector3d((u - K.cx) * z / K.fx, (v - K.cy) * z / K.fy, z);
}

// Organized cloud (the labeling case). `depth_m` is CV_32FC1 metres (valid = finite and > 0).
// Returns CV_32FC1 metres of the same size, NaN where there is no value. Query pixels are the
// nonzero pixels of `query_mask` (CV_8UC1) with valid depth; the neighbour cloud is the valid
// depth pixels nonzero in `neighbor_mask` (CV_8UC1). Errors: empty/mistyped/mis-sized images,
// non-positive focal lengths, radius <= 0.
StatusOr<cv::Mat> ComputeOrganizedRoughness(const cv::Mat& depth_m, const PinholeCamera& K,
                                            const cv::Mat& query_mask, const cv::Mat& neighbor_mask,
                                            const RoughnessOptions& options);

// Unorganized cloud: one value per point, in input order, NaN where there is none (also for
// non-finite input points, which are not part of the cloud). Every point is a query and a
// neighbour. A radius that is not > 0 gives all NaN (use RoughnessOptions::Check first).
std::vector<double> ComputeRoughness(const std::vector<Eigen::Vector3d>& points,
                                     const RoughnessOptions& options);

// Table 3.2: [0, 0.04) -> 0, [0.04, 0.07) -> 1, [0.07, 0.09) -> 2, >= 0.09 -> 3 (metres).
// NaN or negative -> -1 (no value; callers map it to their no-information class).
int P2PClass(double distance_m);

// "abs", "max", "mean" (SPEC §7 --p2p_mode).
StatusOr<P2PMode> ParseP2PMode(const std::string& name);
std::string P2PModeName(P2PMode mode);

}  // namespace roughlabel::pointcloud
