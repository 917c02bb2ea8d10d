#include "roughlabel/pointcloud/roughness.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include "moment_tree.h"
#include "roughlabel/core/options_check.h"

namespace roughlabel::pointcloud {
namespace {

using internal::BlockScratch;
using internal::MomentTree;
using internal::Query;
using internal::SortedCloud;

constexpr int kLeafSize = 16;           // points per leaf (tuned with bench/p2p_bench.cc)
constexpr double kVoxelsPerRadius = 4;  // unorganized: finest voxel = r / 4
constexpr int kMortonBits3 = 21;        // bits per axis of a 3-D Morton key (63 bits)
constexpr size_t kChunk = 4;            // query blocks per work item
constexpr int kPixelBlockShift = 2;     // organized query blocks: 2x2 pixel tiles
constexpr int kVoxelBlockShift = 0;     // unorganized query blocks: one voxel

uint64_t Spread2(uint64_t x) {  // 16 bits -> every other bit
  x &= 0xffff;
  x = (x | (x << 8)) & 0x00ff00ff;
  x = (x | (x << 4)) & 0x0f0f0f0f;
  x = (x | (x << 2)) & 0x33333333;
  x = (x | (x << 1)) & 0x55555555;
  return x;
}

uint64_t Spread3(uint64_t x) {  // 21 bits -> every third bit
  x &= 0x1fffff;
  x = (x | (x << 32)) & 0x1f00000000ffffULL;
  x = (x | (x << 16)) & 0x1f0000ff0000ffULL;
  x = (x | (x << 8)) & 0x100f00f00f00f00fULL;
  x = (x | (x << 4)) & 0x10c30c30c30c30c3ULL;
  x = (x | (x << 2)) & 0x1249249249249249ULL;
  return x;
}

uint64_t PixelKey(int u, int v) { return (Spread2(v) << 1) | Spread2(u); }

// Pixel range [lo, hi] that holds the projection of every point of the ball (centre c,
// radius r): the exact tangent planes x = t z through the camera centre, t = (XZ +- r
// sqrt(X^2 + Z^2 - r^2)) / (Z^2 - r^2), plus one pixel of margin. A ball reaching z <= 0
// projects without bound: the whole image.
void SphereWindow(double X, double Z, double r, double f, double pc, int size, int32_t* lo,
                  int32_t* hi) {
  *lo = 0;
  *hi = size - 1;
  if (!(Z > r)) return;
  const double den = Z * Z - r * r;
  const double disc = std::sqrt(X * X + den);
  const double a = pc + f * (X * Z - r * disc) / den;
  const double b = pc + f * (X * Z + r * disc) / den;
  const double lo_d = std::floor(a) - 1.0, hi_d = std::ceil(b) + 1.0;
  if (lo_d > 0) *lo = static_cast<int32_t>(std::min<double>(lo_d, size));
  if (hi_d < size - 1) *hi = static_cast<int32_t>(std::max<double>(hi_d, -1));
}

bool ValidDepth(float z) { return std::isfinite(z) && z > 0.0f; }

}  // namespace

StatusOr<cv::Mat> ComputeOrganizedRoughness(const cv::Mat& depth_m, const PinholeCamera& K,
                                            const cv::Mat& query_mask, const cv::Mat& neighbor_mask,
                                            const RoughnessOptions& options) {
  ROUGHLABEL_RETURN_IF_ERROR(options.Check());
  if (depth_m.empty() || depth_m.type() != CV_32FC1) {
    return Status::Error(
        "point-to-plane roughness needs a non-empty CV_32FC1 depth image (metres)");
  }
  if (query_mask.size() != depth_m.size() || query_mask.type() != CV_8UC1 ||
      neighbor_mask.size() != depth_m.size() || neighbor_mask.type() != CV_8UC1) {
    return Status::Error(
        "point-to-plane roughness: query and neighbour masks must be CV_8UC1 of "
        "the depth image's size");
  }
  if (!(std::isfinite(K.fx) && std::isfinite(K.fy) && K.fx > 0 && K.fy > 0 && std::isfinite(K.cx) &&
        std::isfinite(K.cy))) {
    return Status::Error(
        "point-to-plane roughness: camera intrinsics need finite fx, fy > 0 and "
        "finite cx, cy (check CameraInfo or the rig's camera: block)");
  }
  const int W = depth_m.cols, H = depth_m.rows;
  if (W > 65535 || H > 65535) return Status::Error("depth image larger than 65535 pixels");

  // Neighbour cloud in Morton order of its pixels (eq. 3.1-3.2).
  std::vector<std::pair<uint64_t, int32_t>> order;
  std::vector<std::pair<uint64_t, int32_t>> queries_order;
  for (int v = 0; v < H; ++v) {
    const float* d = depth_m.ptr<float>(v);
    const uint8_t* nm = neighbor_mask.ptr<uint8_t>(v);
    const uint8_t* qm = query_mask.ptr<uint8_t>(v);
    for (int u = 0; u < W; ++u) {
      if (!ValidDepth(d[u])) continue;
      if (nm[u]) order.emplace_back(PixelKey(u, v), v * W + u);
      if (qm[u]) queries_order.emplace_back(PixelKey(u, v), v * W + u);
    }
  }
  std::sort(order.begin(), order.end());
  std::sort(queries_order.begin(), queries_order.end());
  SortedCloud cloud;
  const size_t n = order.size();
  cloud.x.resize(n);
  cloud.y.resize(n);
  cloud.z.resize(n);
  cloud.id.resize(n);
  cloud.u.resize(n);
  cloud.v.resize(n);
  cloud.key.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const int pix = order[i].second, u = pix % W, v = pix / W;
    const Eigen::Vector3d p = BackProject(u, v, depth_m.at<float>(v, u), K);
    cloud.x[i] = p[0];
    cloud.y[i] = p[1];
    cloud.z[i] = p[2];
    cloud.id[i] = pix;
    cloud.u[i] = u;
    cloud.v[i] = v;
    cloud.key[i] = order[i].first;
  }
  const MomentTree tree(std::move(cloud), 2, 16, kLeafSize);

  cv::Mat out(H, W, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  const double r = options.radius_m;
  std::vector<uint64_t> query_keys(queries_order.size());
  for (size_t k = 0; k < queries_order.size(); ++k) query_keys[k] = queries_order[k].first;
  const std::vector<uint32_t> blocks = internal::BlockStarts(query_keys, kPixelBlockShift, 64);
  internal::ParallelChunks(
      blocks.size() - 1, options.num_threads, kChunk,
      [&](size_t b, size_t e, BlockScratch* scratch) {
        std::vector<Query> queries;
        std::vector<double> values;
        for (size_t blk = b; blk < e; ++blk) {
          queries.clear();
          for (uint32_t k = blocks[blk]; k < blocks[blk + 1]; ++k) {
            const int pix = queries_order[k].second, u = pix % W, v = pix / W;
            Query query;
            query.q = BackProject(u, v, depth_m.at<float>(v, u), K);
            query.id = pix;
            query.in_cloud = neighbor_mask.at<uint8_t>(v, u) != 0;
            SphereWindow(query.q[0], query.q[2], r, K.fx, K.cx, W, &query.u_lo, &query.u_hi);
            SphereWindow(query.q[1], query.q[2], r, K.fy, K.cy, H, &query.v_lo, &query.v_hi);
            queries.push_back(query);
          }
          values.resize(queries.size());
          internal::EvaluateBlock(tree, queries.data(), queries.size(), options, scratch,
                                  values.data());
          for (size_t j = 0; j < queries.size(); ++j) {
            const int pix = static_cast<int>(queries[j].id);
            out.at<float>(pix / W, pix % W) = static_cast<float>(values[j]);
          }
        }
      });
  return out;
}

namespace {

// Axis-k voxel coordinates of points[finite[j]] for a cloud too wide for 21 bits at voxel
// size s: the sorted coordinates cut into runs narrower than s, numbered in order (gaps take
// no numbers), scaled down only if there are more than max_cells + 1 runs. Points in one run
// share a number and the order along the axis is kept, so the Morton tree stays a spatial
// hierarchy with leaves of about r / 4; with one uniform grid over the extent instead, a
// single far outlier put every other point into one voxel (one leaf: every query tested every
// point). Differences only, never p / s: finite at any coordinate (an overflow to inf starts
// a new run).
std::vector<uint64_t> RankedCells(const std::vector<Eigen::Vector3d>& points,
                                  const std::vector<uint32_t>& finite, int k, double s,
                                  double max_cells) {
  std::vector<double> values(finite.size());
  for (size_t j = 0; j < finite.size(); ++j) values[j] = points[finite[j]][k];
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  std::vector<double> run(values.size());
  double start = values.empty() ? 0.0 : values[0], id = 0.0;
  for (size_t u = 0; u < values.size(); ++u) {
    if (values[u] - start >= s) {
      start = values[u];
      id += 1.0;
    }
    run[u] = id;
  }
  const double scale = id > max_cells ? max_cells / id : 1.0;
  std::vector<uint64_t> out(finite.size());
  for (size_t j = 0; j < finite.size(); ++j) {
    const size_t u = static_cast<size_t>(
        std::lower_bound(values.begin(), values.end(), points[finite[j]][k]) - values.begin());
    out[j] = static_cast<uint64_t>(std::floor(run[u] * scale));
  }
  return out;
}

}  // namespace

namespace internal {

std::vector<uint64_t> VoxelKeys(const std::vector<Eigen::Vector3d>& points,
                                const std::vector<uint32_t>& finite, const Eigen::Vector3d& lo,
                                const Eigen::Vector3d& hi, double radius_m) {
  // Voxel size r / 4. When the extent does not fit 21 bits per axis at that size (one point
  // 1e12 m away), the occupied cells are numbered by rank instead (RankedCells).
  const double max_cells = static_cast<double>((1 << kMortonBits3) - 2);
  const double extent = (hi - lo).maxCoeff();
  const double s = radius_m / kVoxelsPerRadius;
  const bool ranked = !(extent / max_cells * 1.000001 <= s);
  std::vector<uint64_t> cells[3];
  if (ranked) {
    for (int k = 0; k < 3; ++k) cells[k] = RankedCells(points, finite, k, s, max_cells);
  }
  std::vector<uint64_t> keys(finite.size());
  for (size_t j = 0; j < finite.size(); ++j) {
    const uint32_t i = finite[j];
    uint64_t key = 0;
    for (int k = 0; k < 3; ++k) {
      uint64_t ic;
      if (ranked) {
        ic = cells[k][j];
      } else {
        const double c = std::floor((points[i][k] - lo[k]) / s);
        ic = static_cast<uint64_t>(std::min(std::max(c, 0.0), max_cells));
      }
      key |= Spread3(ic) << (2 - k);
    }
    keys[j] = key;
  }
  return keys;
}

}  // namespace internal

std::vector<double> ComputeRoughness(const std::vector<Eigen::Vector3d>& points,
                                     const RoughnessOptions& options) {
  std::vector<double> out(points.size(), std::numeric_limits<double>::quiet_NaN());
  if (!options.Check().ok()) return out;
  std::vector<uint32_t> finite;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    finite.push_back(static_cast<uint32_t>(i));
    lo = lo.cwiseMin(points[i]);
    hi = hi.cwiseMax(points[i]);
  }
  if (finite.empty()) return out;
  const std::vector<uint64_t> keys = internal::VoxelKeys(points, finite, lo, hi, options.radius_m);
  std::vector<std::pair<uint64_t, uint32_t>> order;
  order.reserve(finite.size());
  for (size_t j = 0; j < finite.size(); ++j) order.emplace_back(keys[j], finite[j]);
  std::sort(order.begin(), order.end());
  SortedCloud cloud;
  const size_t n = order.size();
  cloud.x.resize(n);
  cloud.y.resize(n);
  cloud.z.resize(n);
  cloud.id.resize(n);
  cloud.key.resize(n);
  for (size_t j = 0; j < n; ++j) {
    const Eigen::Vector3d& p = points[order[j].second];
    cloud.x[j] = p[0];
    cloud.y[j] = p[1];
    cloud.z[j] = p[2];
    cloud.id[j] = order[j].second;
    cloud.key[j] = order[j].first;
  }
  const std::vector<uint32_t> blocks = internal::BlockStarts(cloud.key, kVoxelBlockShift, 64);
  const MomentTree tree(std::move(cloud), 3, kMortonBits3, kLeafSize);
  internal::ParallelChunks(blocks.size() - 1, options.num_threads, kChunk,
                           [&](size_t b, size_t e, BlockScratch* scratch) {
                             std::vector<Query> queries;
                             std::vector<double> values;
                             for (size_t blk = b; blk < e; ++blk) {
                               queries.clear();
                               for (uint32_t j = blocks[blk]; j < blocks[blk + 1]; ++j) {
                                 Query query;
                                 query.id = order[j].second;
                                 query.q = points[order[j].second];
                                 query.in_cloud = true;
                                 queries.push_back(query);
                               }
                               values.resize(queries.size());
                               internal::EvaluateBlock(tree, queries.data(), queries.size(),
                                                       options, scratch, values.data());
                               for (size_t j = 0; j < queries.size(); ++j)
                                 out[queries[j].id] = values[j];
                             }
                           });
  return out;
}

int P2PClass(double distance_m) {
  if (!(distance_m >= 0.0)) return -1;  // NaN or negative: no value
  if (distance_m < 0.04) return 0;      // Table 3.2
  if (distance_m < 0.07) return 1;
  if (distance_m < 0.09) return 2;
  return 3;
}

StatusOr<P2PMode> ParseP2PMode(const std::string& name) {
  if (name == "abs") return P2PMode::kAbs;
  if (name == "max") return P2PMode::kMax;
  if (name == "mean") return P2PMode::kMean;
  return Status::Error("unknown point-to-plane mode '" + name + "': use abs, max or mean");
}

std::string P2PModeName(P2PMode mode) {
  switch (mode) {
    case P2PMode::kAbs:
      return "abs";
    case P2PMode::kMax:
      return "max";
    case P2PMode::kMean:
      return "mean";
  }
  return "abs";
}

Status RoughnessOptions::Check() const {
  // 100 m: a neighbourhood wider than any terrain feature; 1e300 overflowed r^2.
  ROUGHLABEL_CHECK_FIELD(Positive(radius_m) && radius_m <= 100.0, "radius_m", "in (0, 100] m",
                         radius_m);
  ROUGHLABEL_CHECK_FIELD(InRange(num_threads, 0, kMaxThreads), "num_threads",
                         "in 0..256 (0 = all cores)", num_threads);
  return Status::Ok();
}

}  // namespace roughlabel::pointcloud
