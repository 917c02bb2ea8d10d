// Internal to the pointcloud module: a bounding-volume tree over a point cloud whose nodes
// carry the count, bounding box, centroid and second moments of their points. A radius query
// adds whole nodes that lie inside the sphere (exact box test) from their moments, skips nodes
// outside it, and tests points one by one only in the leaves the sphere's surface cuts. The
// points are stored sorted by a space-filling key (Morton code of pixels or voxels), so every
// node covers a contiguous range of the structure-of-arrays point storage.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "roughlabel/pointcloud/roughness.h"

namespace roughlabel::pointcloud::internal {

struct Node {
  double lo[3], hi[3];  // bounding box of the node's points
  double mean[3];       // centroid
  double m2[6];         // sum of (p - mean)(p - mean)^T: xx xy xz yy yz zz
  double count;
  uint32_t begin, end;              // point range
  uint32_t child_begin, child_end;  // node range; equal for a leaf
  int32_t u_lo, u_hi, v_lo, v_hi;   // pixel bounds (organized clouds), else 0
};

// Compact copies used by the queries: the box (in float, rounded outwards so that it still
// contains every point), pixel window and ranges in one cache line, the moments apart.
struct NodeBox {
  float lo[3], hi[3];
  int32_t u_lo, u_hi, v_lo, v_hi;
  uint32_t begin, end, child_begin, child_end;
};
struct NodeMoments {
  double mean[3];
  double m2[6];
  double count;
};

// Points sorted by key; `keys` holds `levels` digits of `bits_per_level` bits, most
// significant first (2 for a pixel quadtree, 3 for a voxel octree).
struct SortedCloud {
  std::vector<double> x, y, z;
  std::vector<int64_t> id;    // caller's identifier (pixel index or input index)
  std::vector<int32_t> u, v;  // pixel coordinates (organized), empty otherwise
  std::vector<uint64_t> key;
};

class MomentTree {
 public:
  MomentTree(SortedCloud cloud, int bits_per_level, int levels, int leaf_size);

  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<NodeBox>& boxes() const { return boxes_; }
  const std::vector<NodeMoments>& moments() const { return moments_; }
  const SortedCloud& cloud() const { return cloud_; }

 private:
  uint32_t BuildNode(uint32_t slot, uint32_t begin, uint32_t end, int level);
  void LeafStats(Node* node) const;
  void MergeStats(Node* node) const;

  SortedCloud cloud_;
  int bits_per_level_;
  int levels_;
  int leaf_size_;
  std::vector<Node> nodes_;  // nodes_[0] is the root
  std::vector<NodeBox> boxes_;
  std::vector<NodeMoments> moments_;
};

struct Query {
  Eigen::Vector3d q;
  int64_t id = -1;        // the query's id in the cloud, -1 if it is not a cloud point
  bool in_cloud = false;  // q is one of the cloud's points (then it is excluded, by id)
  // Pixel window that holds every cloud point within r (organized clouds only).
  int32_t u_lo = std::numeric_limits<int32_t>::min(), u_hi = std::numeric_limits<int32_t>::max();
  int32_t v_lo = std::numeric_limits<int32_t>::min(), v_hi = std::numeric_limits<int32_t>::max();
};

// Roughness of a block of nearby queries (e.g. one 4x4 pixel tile): the tree is walked once
// for the block's bounding box; nodes inside every query's sphere are shared, and only the
// leaves near the spheres' surfaces are tested per query.
struct BlockScratch {
  std::vector<uint32_t> stack, candidates, ranges;
};
void EvaluateBlock(const MomentTree& tree, const Query* queries, size_t num_queries,
                   const RoughnessOptions& options, BlockScratch* scratch, double* out);

// Plane through the neighbourhood from its moments about q: count n, s1 = sum (p - q),
// s2 = sum (p - q)(p - q)^T (xx xy xz yy yz zz). Returns false when the plane is undefined
// (all points on a line or at one place). `centroid` is relative to q.
bool PlaneFromMoments(double n, const double s1[3], const double s2[6], Eigen::Vector3d* centroid,
                      Eigen::Vector3d* normal);

// Relative size of the middle eigenvalue under which a neighbourhood counts as a line.
constexpr double kDegenerateRatio = 1e-10;

// Runs fn(begin, end, scratch) over [0, n) in chunks on `num_threads` threads (0 = all cores).
void ParallelChunks(size_t n, int num_threads, size_t chunk,
                    const std::function<void(size_t, size_t, BlockScratch*)>& fn);

// Tests only: false makes the point loops use SSE2/scalar code even on AVX2 CPUs.
void AllowAvx2ForTesting(bool allow);

// 3-D Morton keys (21 bits per axis) of points[finite[j]] for an unorganized cloud whose
// finite points span [lo, hi]: voxels of radius_m / 4 from lo. When that grid does not fit 21
// bits per axis (a far outlier), each axis numbers its occupied voxels in order instead, so
// the gaps take no bits and points stay in radius_m / 4 voxels.
std::vector<uint64_t> VoxelKeys(const std::vector<Eigen::Vector3d>& points,
                                const std::vector<uint32_t>& finite, const Eigen::Vector3d& lo,
                                const Eigen::Vector3d& hi, double radius_m);

// Splits keys (sorted) into blocks of consecutive entries sharing key >> shift, at most
// max_size long: returns the block starts plus a final end.
std::vector<uint32_t> BlockStarts(const std::vector<uint64_t>& keys, int shift, size_t max_size);

}  // namespace roughlabel::pointcloud::internal
