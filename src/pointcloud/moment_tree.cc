#include "moment_tree.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

namespace roughlabel::pointcloud::internal {
namespace {

// Squared distance from q to the nearest point of the box. Exact as a bound: for any point p
// in the box, the rounded |p - q|^2 (computed as dx*dx + dy*dy + dz*dz, the reference's
// formula) is >= this value, since rounding is monotone.
inline double MinDist2(const Node& n, const double q[3]) {
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    double d = 0.0;
    if (q[k] < n.lo[k]) d = n.lo[k] - q[k];
    if (q[k] > n.hi[k]) d = q[k] - n.hi[k];
    d2 += d * d;
  }
  return d2;
}

// Squared distance from q to the farthest corner: an upper bound, in the same exact sense.
inline double MaxDist2(const Node& n, const double q[3]) {
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double d = std::max(q[k] - n.lo[k], n.hi[k] - q[k]);
    d2 += d * d;
  }
  return d2;
}

inline bool OutsideWindow(const Node& n, const Query& w) {
  return n.u_hi < w.u_lo || n.u_lo > w.u_hi || n.v_hi < w.v_lo || n.v_lo > w.v_hi;
}

struct Moments {
  double n = 0, sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;

  // Adds a whole node (moments about its centroid shifted to q: parallel-axis theorem).
  void AddNode(const Node& node, const double q[3]) {
    const double c = node.count;
    const double dx = node.mean[0] - q[0], dy = node.mean[1] - q[1], dz = node.mean[2] - q[2];
    n += c;
    sx += c * dx;
    sy += c * dy;
    sz += c * dz;
    sxx += node.m2[0] + c * dx * dx;
    sxy += node.m2[1] + c * dx * dy;
    sxz += node.m2[2] + c * dx * dz;
    syy += node.m2[3] + c * dy * dy;
    syz += node.m2[4] + c * dy * dz;
    szz += node.m2[5] + c * dz * dz;
  }

  // Adds the points of [b, e) within r (exact test, the reference's formula).
  void AddPoints(const SortedCloud& cl, uint32_t b, uint32_t e, const double q[3], double r2) {
    const double* X = cl.x.data();
    const double* Y = cl.y.data();
    const double* Z = cl.z.data();
    double an = 0, ax = 0, ay = 0, az = 0, axx = 0, axy = 0, axz = 0, ayy = 0, ayz = 0, azz = 0;
    for (uint32_t i = b; i < e; ++i) {
      const double dx = X[i] - q[0], dy = Y[i] - q[1], dz = Z[i] - q[2];
      const double d2 = dx * dx + dy * dy + dz * dz;
      const double w = d2 <= r2 ? 1.0 : 0.0;
      const double wx = w * dx, wy = w * dy, wz = w * dz;
      an += w;
      ax += wx;
      ay += wy;
      az += wz;
      axx += wx * dx;
      axy += wx * dy;
      axz += wx * dz;
      ayy += wy * dy;
      ayz += wy * dz;
      azz += wz * dz;
    }
    n += an;
    sx += ax;
    sy += ay;
    sz += az;
    sxx += axx;
    sxy += axy;
    sxz += axz;
    syy += ayy;
    syz += ayz;
    szz += azz;
  }
};

// Second pass for kMax / kMean: distances of the neighbours to the plane (n, c), where c is the
// centroid relative to q. Mean: the sum over every cloud point within r (q's own term is
// corrected by the caller). Max: q itself is skipped by id unless include_query.
struct DistancePass {
  Eigen::Vector3d normal, c;
  double sum = 0.0, max = 0.0, r2 = 0.0;
  bool want_max = false;
  int64_t skip_id = -1;

  // Signed distance interval of a node's box: centre a, half-width h.
  void Interval(const Node& node, const double q[3], double* a, double* h) const {
    *a = 0.0;
    *h = 0.0;
    for (int k = 0; k < 3; ++k) {
      *a += normal[k] * (0.5 * (node.lo[k] + node.hi[k]) - q[k] - c[k]);
      *h += std::abs(normal[k]) * 0.5 * (node.hi[k] - node.lo[k]);
    }
  }

  void Points(const SortedCloud& cl, uint32_t b, uint32_t e, const double q[3], bool test) {
    const double nx = normal[0], ny = normal[1], nz = normal[2];
    const double off = normal.dot(c);
    for (uint32_t i = b; i < e; ++i) {
      const double dx = cl.x[i] - q[0], dy = cl.y[i] - q[1], dz = cl.z[i] - q[2];
      if (test && dx * dx + dy * dy + dz * dz > r2) continue;
      if (want_max && cl.id[i] == skip_id) continue;
      const double d = std::abs(nx * dx + ny * dy + nz * dz - off);
      sum += d;
      max = std::max(max, d);
    }
  }
};

}  // namespace

bool PlaneFromMoments(double n, const double s1[3], const double s2[6], Eigen::Vector3d* centroid,
                      Eigen::Vector3d* normal) {
  const double inv = 1.0 / n;
  const Eigen::Vector3d m(s1[0] * inv, s1[1] * inv, s1[2] * inv);
  Eigen::Matrix3d C;  // eq. 3.8, about the centroid
  C(0, 0) = s2[0] * inv - m[0] * m[0];
  C(0, 1) = C(1, 0) = s2[1] * inv - m[0] * m[1];
  C(0, 2) = C(2, 0) = s2[2] * inv - m[0] * m[2];
  C(1, 1) = s2[3] * inv - m[1] * m[1];
  C(1, 2) = C(2, 1) = s2[4] * inv - m[1] * m[2];
  C(2, 2) = s2[5] * inv - m[2] * m[2];
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(C);  // closed form; eigenvalues ascending
  const Eigen::Vector3d& l = es.eigenvalues();
  if (!(l[2] > 0.0) || !(l[1] > kDegenerateRatio * l[2])) return false;
  *centroid = m;
  *normal = es.eigenvectors().col(0);
  return true;
}

MomentTree::MomentTree(SortedCloud cloud, int bits_per_level, int levels, int leaf_size)
    : cloud_(std::move(cloud)),
      bits_per_level_(bits_per_level),
      levels_(levels),
      leaf_size_(leaf_size) {
  const uint32_t n = static_cast<uint32_t>(cloud_.x.size());
  nodes_.reserve(2 * (n / std::max(1, leaf_size_)) + 16);
  nodes_.emplace_back();
  BuildNode(0, 0, n, 0);
}

uint32_t MomentTree::BuildNode(uint32_t slot, uint32_t begin, uint32_t end, int level) {
  const uint64_t mask = (uint64_t{1} << bits_per_level_) - 1;
  auto digit = [&](uint32_t i, int lev) {
    return (cloud_.key[i] >> (bits_per_level_ * (levels_ - 1 - lev))) & mask;
  };
  // Skip levels where every point has the same digit (no split).
  while (level < levels_ && end - begin > static_cast<uint32_t>(leaf_size_) &&
         digit(begin, level) == digit(end - 1, level)) {
    ++level;
  }
  Node node{};
  node.begin = begin;
  node.end = end;
  if (level >= levels_ || end - begin <= static_cast<uint32_t>(leaf_size_)) {
    node.child_begin = node.child_end = 0;
    LeafStats(&node);
    nodes_[slot] = node;
    return slot;
  }
  // Children: runs of equal digit (keys are sorted), reserved contiguously.
  std::vector<std::pair<uint32_t, uint32_t>> runs;
  for (uint32_t i = begin; i < end;) {
    const uint64_t d = digit(i, level);
    uint32_t j = i + 1;
    while (j < end && digit(j, level) == d) ++j;
    runs.emplace_back(i, j);
    i = j;
  }
  node.child_begin = static_cast<uint32_t>(nodes_.size());
  node.child_end = node.child_begin + static_cast<uint32_t>(runs.size());
  nodes_.resize(node.child_end);
  for (size_t k = 0; k < runs.size(); ++k) {
    BuildNode(node.child_begin + static_cast<uint32_t>(k), runs[k].first, runs[k].second,
              level + 1);
  }
  MergeStats(&node);
  nodes_[slot] = node;
  return slot;
}

void MomentTree::LeafStats(Node* node) const {
  const SortedCloud& c = cloud_;
  const bool pix = !c.u.empty();
  for (int k = 0; k < 3; ++k) {
    node->lo[k] = std::numeric_limits<double>::infinity();
    node->hi[k] = -std::numeric_limits<double>::infinity();
  }
  node->u_lo = node->v_lo = pix ? std::numeric_limits<int32_t>::max() : 0;
  node->u_hi = node->v_hi = pix ? std::numeric_limits<int32_t>::min() : 0;
  double sx = 0, sy = 0, sz = 0;
  for (uint32_t i = node->begin; i < node->end; ++i) {
    const double p[3] = {c.x[i], c.y[i], c.z[i]};
    for (int k = 0; k < 3; ++k) {
      node->lo[k] = std::min(node->lo[k], p[k]);
      node->hi[k] = std::max(node->hi[k], p[k]);
    }
    sx += p[0];
    sy += p[1];
    sz += p[2];
    if (pix) {
      node->u_lo = std::min(node->u_lo, c.u[i]);
      node->u_hi = std::max(node->u_hi, c.u[i]);
      node->v_lo = std::min(node->v_lo, c.v[i]);
      node->v_hi = std::max(node->v_hi, c.v[i]);
    }
  }
  node->count = static_cast<double>(node->end - node->begin);
  const double inv = 1.0 / node->count;
  node->mean[0] = sx * inv;
  node->mean[1] = sy * inv;
  node->mean[2] = sz * inv;
  for (double& m : node->m2) m = 0.0;
  for (uint32_t i = node->begin; i < node->end; ++i) {
    const double dx = c.x[i] - node->mean[0], dy = c.y[i] - node->mean[1],
                 dz = c.z[i] - node->mean[2];
    node->m2[0] += dx * dx;
    node->m2[1] += dx * dy;
    node->m2[2] += dx * dz;
    node->m2[3] += dy * dy;
    node->m2[4] += dy * dz;
    node->m2[5] += dz * dz;
  }
}

void MomentTree::MergeStats(Node* node) const {
  node->count = 0;
  for (int k = 0; k < 3; ++k) {
    node->lo[k] = std::numeric_limits<double>::infinity();
    node->hi[k] = -std::numeric_limits<double>::infinity();
    node->mean[k] = 0.0;
  }
  node->u_lo = node->v_lo = std::numeric_limits<int32_t>::max();
  node->u_hi = node->v_hi = std::numeric_limits<int32_t>::min();
  for (uint32_t c = node->child_begin; c < node->child_end; ++c) {
    const Node& ch = nodes_[c];
    node->count += ch.count;
    for (int k = 0; k < 3; ++k) {
      node->lo[k] = std::min(node->lo[k], ch.lo[k]);
      node->hi[k] = std::max(node->hi[k], ch.hi[k]);
      node->mean[k] += ch.count * ch.mean[k];
    }
    node->u_lo = std::min(node->u_lo, ch.u_lo);
    node->u_hi = std::max(node->u_hi, ch.u_hi);
    node->v_lo = std::min(node->v_lo, ch.v_lo);
    node->v_hi = std::max(node->v_hi, ch.v_hi);
  }
  for (int k = 0; k < 3; ++k) node->mean[k] /= node->count;
  for (double& m : node->m2) m = 0.0;
  for (uint32_t c = node->child_begin; c < node->child_end; ++c) {
    const Node& ch = nodes_[c];
    const double dx = ch.mean[0] - node->mean[0], dy = ch.mean[1] - node->mean[1],
                 dz = ch.mean[2] - node->mean[2];
    node->m2[0] += ch.m2[0] + ch.count * dx * dx;
    node->m2[1] += ch.m2[1] + ch.count * dx * dy;
    node->m2[2] += ch.m2[2] + ch.count * dx * dz;
    node->m2[3] += ch.m2[3] + ch.count * dy * dy;
    node->m2[4] += ch.m2[4] + ch.count * dy * dz;
    node->m2[5] += ch.m2[5] + ch.count * dz * dz;
  }
}

double EvaluateQuery(const MomentTree& tree, const Query& query, const RoughnessOptions& options,
                     std::vector<uint32_t>* stack) {
  const std::vector<Node>& nodes = tree.nodes();
  const SortedCloud& cloud = tree.cloud();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (cloud.x.empty()) return nan;
  const double r2 = options.radius_m * options.radius_m;
  const double q[3] = {query.q[0], query.q[1], query.q[2]};

  // Pass 1: moments about q of every cloud point within r (q itself adds zeros).
  Moments m;
  stack->clear();
  stack->push_back(0);
  while (!stack->empty()) {
    const Node& node = nodes[stack->back()];
    stack->pop_back();
    if (OutsideWindow(node, query) || MinDist2(node, q) > r2) continue;
    if (MaxDist2(node, q) <= r2) {
      m.AddNode(node, q);
    } else if (node.child_begin == node.child_end) {
      m.AddPoints(cloud, node.begin, node.end, q, r2);
    } else {
      for (uint32_t c = node.child_begin; c < node.child_end; ++c) stack->push_back(c);
    }
  }
  // Neighbourhood size: q is excluded (CloudCompare) or included (thesis eq. 3.6).
  const double count = m.n - (query.in_cloud ? 1.0 : 0.0) + (options.include_query ? 1.0 : 0.0);
  if (count < 3.0) return nan;
  const double s1[3] = {m.sx, m.sy, m.sz};
  const double s2[6] = {m.sxx, m.sxy, m.sxz, m.syy, m.syz, m.szz};
  Eigen::Vector3d c, normal;
  if (!PlaneFromMoments(count, s1, s2, &c, &normal)) return nan;
  const double q_term = std::abs(normal.dot(c));  // eq. 3.9: |n . (q - c)|
  if (options.mode == P2PMode::kAbs) return q_term;

  // Pass 2 (eq. 3.10 / 3.11).
  DistancePass pass;
  pass.normal = normal;
  pass.c = c;
  pass.r2 = r2;
  pass.want_max = options.mode == P2PMode::kMax;
  pass.skip_id = (query.in_cloud && !options.include_query) ? query.id : -2;
  stack->clear();
  stack->push_back(0);
  while (!stack->empty()) {
    const Node& node = nodes[stack->back()];
    stack->pop_back();
    if (OutsideWindow(node, query) || MinDist2(node, q) > r2) continue;
    double a, h;
    pass.Interval(node, q, &a, &h);
    if (pass.want_max && std::abs(a) + h <= pass.max) continue;  // cannot raise the max
    const bool inside = MaxDist2(node, q) <= r2;
    if (inside && !pass.want_max && (a - h > 0.0 || a + h < 0.0)) {
      // Whole node on one side of the plane: sum |n.(p - q - c)| from its centroid.
      const double s = normal[0] * (node.mean[0] - q[0]) + normal[1] * (node.mean[1] - q[1]) +
                       normal[2] * (node.mean[2] - q[2]) - normal.dot(c);
      pass.sum += node.count * std::abs(s);
      continue;
    }
    if (node.child_begin != node.child_end) {
      for (uint32_t ch = node.child_begin; ch < node.child_end; ++ch) stack->push_back(ch);
    } else {
      pass.Points(cloud, node.begin, node.end, q, !inside);
    }
  }
  if (pass.want_max) {
    double best = pass.max;
    if (options.include_query && !query.in_cloud) best = std::max(best, q_term);
    return best;
  }
  double sum = pass.sum;
  if (query.in_cloud && !options.include_query) sum -= q_term;
  if (options.include_query && !query.in_cloud) sum += q_term;
  return std::max(0.0, sum) / count;
}

void ParallelChunks(size_t n, int num_threads, size_t chunk,
                    const std::function<void(size_t, size_t, std::vector<uint32_t>*)>& fn) {
  int threads = num_threads > 0
                    ? num_threads
                    : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const size_t chunks = (n + chunk - 1) / chunk;
  threads = static_cast<int>(std::min<size_t>(threads, std::max<size_t>(1, chunks)));
  std::atomic<size_t> next{0};
  auto worker = [&]() {
    std::vector<uint32_t> stack;
    stack.reserve(1024);
    for (size_t k = next.fetch_add(1); k < chunks; k = next.fetch_add(1)) {
      fn(k * chunk, std::min(n, (k + 1) * chunk), &stack);
    }
  };
  if (threads <= 1) {
    worker();
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
}

}  // namespace roughlabel::pointcloud::internal
