#include "moment_tree.h"

#include <Eigen/Eigenvalues>

#include "roughlabel/core/parallel.h"
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif
#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

namespace roughlabel::pointcloud::internal {
namespace {

// Squared distances from q to the nearest point and to the farthest corner of the box. Exact
// as bounds: for any point p in the box, the rounded |p - q|^2 (computed as dx*dx + dy*dy +
// dz*dz, the reference's formula) lies between the two, since rounding is monotone.
inline void BoxDist2(const NodeBox& n, const double q[3], double* near2, double* far2) {
  double a = 0.0, b = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double lo = q[k] - n.lo[k], hi = n.hi[k] - q[k];  // both >= 0 inside the slab
    const double dn = lo < 0.0 ? -lo : (hi < 0.0 ? -hi : 0.0);
    const double df = std::max(lo, hi);
    a += dn * dn;
    b += df * df;
  }
  *near2 = a;
  *far2 = b;
}

inline bool OutsideWindow(const NodeBox& n, const Query& w) {
  return n.u_hi < w.u_lo || n.u_lo > w.u_hi || n.v_hi < w.v_lo || n.v_lo > w.v_hi;
}

#if defined(__x86_64__) && defined(__GNUC__)
#define ROUGHLABEL_P2P_AVX2 1
// Sums over the points of [b, e) within r: out = {n, sx, sy, sz, sxx, sxy, sxz, syy, syz, szz}.
// Four points at a time with AVX2 (chosen at run time; no FMA, so every lane rounds exactly
// like the scalar reference formula). Returns the first index it did not process.
__attribute__((target("avx2"))) uint32_t AddPointsAvx2(const double* X, const double* Y,
                                                       const double* Z, uint32_t b, uint32_t e,
                                                       const double q[3], double r2,
                                                       double out[10]) {
  const __m256d qx = _mm256_set1_pd(q[0]), qy = _mm256_set1_pd(q[1]), qz = _mm256_set1_pd(q[2]);
  const __m256d rr = _mm256_set1_pd(r2), one = _mm256_set1_pd(1.0);
  __m256d vn = _mm256_setzero_pd(), vx = vn, vy = vn, vz = vn, vxx = vn, vxy = vn, vxz = vn,
          vyy = vn, vyz = vn, vzz = vn;
  uint32_t i = b;
  for (; i + 4 <= e; i += 4) {
    const __m256d dx = _mm256_sub_pd(_mm256_loadu_pd(X + i), qx);
    const __m256d dy = _mm256_sub_pd(_mm256_loadu_pd(Y + i), qy);
    const __m256d dz = _mm256_sub_pd(_mm256_loadu_pd(Z + i), qz);
    const __m256d d2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                     _mm256_mul_pd(dz, dz));
    const __m256d m = _mm256_cmp_pd(d2, rr, _CMP_LE_OQ);
    const __m256d wx = _mm256_and_pd(m, dx), wy = _mm256_and_pd(m, dy), wz = _mm256_and_pd(m, dz);
    vn = _mm256_add_pd(vn, _mm256_and_pd(m, one));
    vx = _mm256_add_pd(vx, wx);
    vy = _mm256_add_pd(vy, wy);
    vz = _mm256_add_pd(vz, wz);
    vxx = _mm256_add_pd(vxx, _mm256_mul_pd(wx, dx));
    vxy = _mm256_add_pd(vxy, _mm256_mul_pd(wx, dy));
    vxz = _mm256_add_pd(vxz, _mm256_mul_pd(wx, dz));
    vyy = _mm256_add_pd(vyy, _mm256_mul_pd(wy, dy));
    vyz = _mm256_add_pd(vyz, _mm256_mul_pd(wy, dz));
    vzz = _mm256_add_pd(vzz, _mm256_mul_pd(wz, dz));
  }
  const __m256d v[10] = {vn, vx, vy, vz, vxx, vxy, vxz, vyy, vyz, vzz};
  for (int k = 0; k < 10; ++k) {
    alignas(32) double lane[4];
    _mm256_store_pd(lane, v[k]);
    out[k] += (lane[0] + lane[1]) + (lane[2] + lane[3]);
  }
  return i;
}

// The same over several ranges [r[0], r[1]), [r[2], r[3]), ... keeping the sums in registers;
// each range's tail (< 4 points) is added one point at a time.
__attribute__((target("avx2"))) void AddRangesAvx2(const double* X, const double* Y,
                                                   const double* Z, const uint32_t* r,
                                                   size_t num_ranges, const double q[3], double r2,
                                                   double out[10]) {
  const __m256d qx = _mm256_set1_pd(q[0]), qy = _mm256_set1_pd(q[1]), qz = _mm256_set1_pd(q[2]);
  const __m256d rr = _mm256_set1_pd(r2), one = _mm256_set1_pd(1.0);
  __m256d vn = _mm256_setzero_pd(), vx = vn, vy = vn, vz = vn, vxx = vn, vxy = vn, vxz = vn,
          vyy = vn, vyz = vn, vzz = vn;
  double t[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (size_t k = 0; k < num_ranges; ++k) {
    const uint32_t e = r[2 * k + 1];
    uint32_t i = r[2 * k];
    for (; i + 4 <= e; i += 4) {
      const __m256d dx = _mm256_sub_pd(_mm256_loadu_pd(X + i), qx);
      const __m256d dy = _mm256_sub_pd(_mm256_loadu_pd(Y + i), qy);
      const __m256d dz = _mm256_sub_pd(_mm256_loadu_pd(Z + i), qz);
      const __m256d d2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                       _mm256_mul_pd(dz, dz));
      const __m256d m = _mm256_cmp_pd(d2, rr, _CMP_LE_OQ);
      const __m256d wx = _mm256_and_pd(m, dx), wy = _mm256_and_pd(m, dy), wz = _mm256_and_pd(m, dz);
      vn = _mm256_add_pd(vn, _mm256_and_pd(m, one));
      vx = _mm256_add_pd(vx, wx);
      vy = _mm256_add_pd(vy, wy);
      vz = _mm256_add_pd(vz, wz);
      vxx = _mm256_add_pd(vxx, _mm256_mul_pd(wx, dx));
      vxy = _mm256_add_pd(vxy, _mm256_mul_pd(wx, dy));
      vxz = _mm256_add_pd(vxz, _mm256_mul_pd(wx, dz));
      vyy = _mm256_add_pd(vyy, _mm256_mul_pd(wy, dy));
      vyz = _mm256_add_pd(vyz, _mm256_mul_pd(wy, dz));
      vzz = _mm256_add_pd(vzz, _mm256_mul_pd(wz, dz));
    }
    for (; i < e; ++i) {
      const double dx = X[i] - q[0], dy = Y[i] - q[1], dz = Z[i] - q[2];
      if (dx * dx + dy * dy + dz * dz <= r2) {
        t[0] += 1.0;
        t[1] += dx;
        t[2] += dy;
        t[3] += dz;
        t[4] += dx * dx;
        t[5] += dx * dy;
        t[6] += dx * dz;
        t[7] += dy * dy;
        t[8] += dy * dz;
        t[9] += dz * dz;
      }
    }
  }
  const __m256d v[10] = {vn, vx, vy, vz, vxx, vxy, vxz, vyy, vyz, vzz};
  for (int k = 0; k < 10; ++k) {
    alignas(32) double lane[4];
    _mm256_store_pd(lane, v[k]);
    out[k] += ((lane[0] + lane[1]) + (lane[2] + lane[3])) + t[k];
  }
}

std::atomic<bool> g_allow_avx2{true};

bool HasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has && g_allow_avx2.load(std::memory_order_relaxed);
}
#endif

struct Moments {
  double n = 0, sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;

  // Adds a whole node (moments about its centroid shifted to q: parallel-axis theorem).
  void AddNode(const NodeMoments& node, const double q[3]) {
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

  // AddPoints over the ranges [r[0], r[1]), [r[2], r[3]), ...
  void AddPointRanges(const SortedCloud& cl, const std::vector<uint32_t>& r, const double q[3],
                      double r2) {
#if defined(ROUGHLABEL_P2P_AVX2)
    if (HasAvx2()) {
      double acc[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
      AddRangesAvx2(cl.x.data(), cl.y.data(), cl.z.data(), r.data(), r.size() / 2, q, r2, acc);
      n += acc[0];
      sx += acc[1];
      sy += acc[2];
      sz += acc[3];
      sxx += acc[4];
      sxy += acc[5];
      sxz += acc[6];
      syy += acc[7];
      syz += acc[8];
      szz += acc[9];
      return;
    }
#endif
    for (size_t k = 0; k + 1 < r.size(); k += 2) AddPoints(cl, r[k], r[k + 1], q, r2);
  }

  // The same sums about q instead of o.
  Moments ShiftedTo(const double o[3], const double q[3]) const {
    const double dx = o[0] - q[0], dy = o[1] - q[1], dz = o[2] - q[2];
    Moments r;
    r.n = n;
    r.sx = sx + n * dx;
    r.sy = sy + n * dy;
    r.sz = sz + n * dz;
    r.sxx = sxx + 2.0 * sx * dx + n * dx * dx;
    r.sxy = sxy + sx * dy + sy * dx + n * dx * dy;
    r.sxz = sxz + sx * dz + sz * dx + n * dx * dz;
    r.syy = syy + 2.0 * sy * dy + n * dy * dy;
    r.syz = syz + sy * dz + sz * dy + n * dy * dz;
    r.szz = szz + 2.0 * sz * dz + n * dz * dz;
    return r;
  }

  // Adds the points of [b, e) within r (exact test, the reference's formula). Branch-free:
  // the comparison mask selects the terms; four points at a time with AVX2 where the CPU has
  // it, then two at a time with SSE2, then one.
  void AddPoints(const SortedCloud& cl, uint32_t b, uint32_t e, const double q[3], double r2) {
    const double* X = cl.x.data();
    const double* Y = cl.y.data();
    const double* Z = cl.z.data();
    uint32_t i = b;
#if defined(ROUGHLABEL_P2P_AVX2)
    if (e - b >= 4 && HasAvx2()) {
      double acc[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
      i = AddPointsAvx2(X, Y, Z, b, e, q, r2, acc);
      n += acc[0];
      sx += acc[1];
      sy += acc[2];
      sz += acc[3];
      sxx += acc[4];
      sxy += acc[5];
      sxz += acc[6];
      syy += acc[7];
      syz += acc[8];
      szz += acc[9];
    }
#endif
#if defined(__SSE2__)
    const __m128d qx = _mm_set1_pd(q[0]), qy = _mm_set1_pd(q[1]), qz = _mm_set1_pd(q[2]);
    const __m128d rr = _mm_set1_pd(r2), one = _mm_set1_pd(1.0);
    __m128d vn = _mm_setzero_pd(), vx = vn, vy = vn, vz = vn, vxx = vn, vxy = vn, vxz = vn,
            vyy = vn, vyz = vn, vzz = vn;
    for (; i + 2 <= e; i += 2) {
      const __m128d dx = _mm_sub_pd(_mm_loadu_pd(X + i), qx);
      const __m128d dy = _mm_sub_pd(_mm_loadu_pd(Y + i), qy);
      const __m128d dz = _mm_sub_pd(_mm_loadu_pd(Z + i), qz);
      const __m128d d2 =
          _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(dz, dz));
      const __m128d m = _mm_cmple_pd(d2, rr);
      const __m128d wx = _mm_and_pd(m, dx), wy = _mm_and_pd(m, dy), wz = _mm_and_pd(m, dz);
      vn = _mm_add_pd(vn, _mm_and_pd(m, one));
      vx = _mm_add_pd(vx, wx);
      vy = _mm_add_pd(vy, wy);
      vz = _mm_add_pd(vz, wz);
      vxx = _mm_add_pd(vxx, _mm_mul_pd(wx, dx));
      vxy = _mm_add_pd(vxy, _mm_mul_pd(wx, dy));
      vxz = _mm_add_pd(vxz, _mm_mul_pd(wx, dz));
      vyy = _mm_add_pd(vyy, _mm_mul_pd(wy, dy));
      vyz = _mm_add_pd(vyz, _mm_mul_pd(wy, dz));
      vzz = _mm_add_pd(vzz, _mm_mul_pd(wz, dz));
    }
    auto hsum = [](__m128d v) { return _mm_cvtsd_f64(_mm_add_sd(v, _mm_unpackhi_pd(v, v))); };
    n += hsum(vn);
    sx += hsum(vx);
    sy += hsum(vy);
    sz += hsum(vz);
    sxx += hsum(vxx);
    sxy += hsum(vxy);
    sxz += hsum(vxz);
    syy += hsum(vyy);
    syz += hsum(vyz);
    szz += hsum(vzz);
#endif
    for (; i < e; ++i) {
      const double dx = X[i] - q[0], dy = Y[i] - q[1], dz = Z[i] - q[2];
      if (dx * dx + dy * dy + dz * dz <= r2) {
        n += 1.0;
        sx += dx;
        sy += dy;
        sz += dz;
        sxx += dx * dx;
        sxy += dx * dy;
        sxz += dx * dz;
        syy += dy * dy;
        syz += dy * dz;
        szz += dz * dz;
      }
    }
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
  void Interval(const NodeBox& node, const double q[3], double* a, double* h) const {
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
  auto down = [](double x) {
    float f = static_cast<float>(x);
    if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
    return f;
  };
  auto up = [](double x) {
    float f = static_cast<float>(x);
    if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
    return f;
  };
  boxes_.resize(nodes_.size());
  moments_.resize(nodes_.size());
  for (size_t i = 0; i < nodes_.size(); ++i) {
    const Node& nd = nodes_[i];
    NodeBox& b = boxes_[i];
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = n == 0 ? 0.0f : down(nd.lo[k]);
      b.hi[k] = n == 0 ? 0.0f : up(nd.hi[k]);
    }
    b.u_lo = nd.u_lo;
    b.u_hi = nd.u_hi;
    b.v_lo = nd.v_lo;
    b.v_hi = nd.v_hi;
    b.begin = nd.begin;
    b.end = nd.end;
    b.child_begin = nd.child_begin;
    b.child_end = nd.child_end;
    NodeMoments& m = moments_[i];
    for (int k = 0; k < 3; ++k) m.mean[k] = nd.mean[k];
    for (int k = 0; k < 6; ++k) m.m2[k] = nd.m2[k];
    m.count = nd.count;
  }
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

namespace {

// From the moments about q to the roughness value (plane, eq. 3.9, or pass 2 for eq. 3.10/3.11).
double FinishQuery(const MomentTree& tree, const Query& query, const RoughnessOptions& options,
                   const Moments& m, std::vector<uint32_t>* stack) {
  const NodeBox* boxes = tree.boxes().data();
  const NodeMoments* moments = tree.moments().data();
  const SortedCloud& cloud = tree.cloud();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double r2 = options.radius_m * options.radius_m;
  const double q[3] = {query.q[0], query.q[1], query.q[2]};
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
    const uint32_t id = stack->back();
    stack->pop_back();
    const NodeBox& node = boxes[id];
    if (OutsideWindow(node, query)) continue;
    double near2, far2;
    BoxDist2(node, q, &near2, &far2);
    if (near2 > r2) continue;
    double a, h;
    pass.Interval(node, q, &a, &h);
    if (pass.want_max && std::abs(a) + h <= pass.max) continue;  // cannot raise the max
    const bool inside = far2 <= r2;
    if (inside && !pass.want_max && (a - h > 0.0 || a + h < 0.0)) {
      // Whole node on one side of the plane: sum |n.(p - q - c)| from its centroid.
      const NodeMoments& nm = moments[id];
      const double s = normal[0] * (nm.mean[0] - q[0]) + normal[1] * (nm.mean[1] - q[1]) +
                       normal[2] * (nm.mean[2] - q[2]) - normal.dot(c);
      pass.sum += nm.count * std::abs(s);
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

}  // namespace

void EvaluateBlock(const MomentTree& tree, const Query* queries, size_t num_queries,
                   const RoughnessOptions& options, BlockScratch* scratch, double* out) {
  const NodeBox* boxes = tree.boxes().data();
  const NodeMoments* moments = tree.moments().data();
  const SortedCloud& cloud = tree.cloud();
  if (num_queries == 0) return;
  if (cloud.x.empty()) {
    for (size_t j = 0; j < num_queries; ++j) out[j] = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  const double r2 = options.radius_m * options.radius_m;
  // The block's box and the union of its pixel windows.
  Query all = queries[0];
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = queries[0].q[k];
  for (size_t j = 1; j < num_queries; ++j) {
    const Query& qj = queries[j];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], qj.q[k]);
      hi[k] = std::max(hi[k], qj.q[k]);
    }
    all.u_lo = std::min(all.u_lo, qj.u_lo);
    all.u_hi = std::max(all.u_hi, qj.u_hi);
    all.v_lo = std::min(all.v_lo, qj.v_lo);
    all.v_hi = std::max(all.v_hi, qj.v_hi);
  }
  const double o[3] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  // Nodes inside the sphere of every query of the block go into shared moments about o;
  // leaves that only some spheres may reach become per-query candidates.
  Moments shared;
  std::vector<uint32_t>& stack = scratch->stack;
  std::vector<uint32_t>& cand = scratch->candidates;
  std::vector<uint32_t>& ranges = scratch->ranges;
  cand.clear();
  ranges.clear();
  stack.clear();
  stack.push_back(0);
  while (!stack.empty()) {
    const uint32_t id = stack.back();
    stack.pop_back();
    const NodeBox& node = boxes[id];
    if (OutsideWindow(node, all)) continue;
    double near2 = 0.0, far2 = 0.0;  // box-to-box bounds, exact as in BoxDist2
    for (int k = 0; k < 3; ++k) {
      const double g1 = node.lo[k] - hi[k], g2 = lo[k] - node.hi[k];
      const double dn = g1 > 0.0 ? g1 : (g2 > 0.0 ? g2 : 0.0);
      const double df = std::max(node.hi[k] - lo[k], hi[k] - node.lo[k]);
      near2 += dn * dn;
      far2 += df * df;
    }
    if (near2 > r2) continue;
    if (far2 <= r2) {
      shared.AddNode(moments[id], o);
    } else if (node.child_begin == node.child_end) {
      cand.push_back(id);
    } else {
      for (uint32_t c = node.child_begin; c < node.child_end; ++c) stack.push_back(c);
    }
  }
  for (size_t j = 0; j < num_queries; ++j) {
    const Query& query = queries[j];
    const double q[3] = {query.q[0], query.q[1], query.q[2]};
    Moments m = shared.ShiftedTo(o, q);
    for (uint32_t id : cand) {
      const NodeBox& node = boxes[id];
      if (OutsideWindow(node, query)) continue;
      double near2, far2;
      BoxDist2(node, q, &near2, &far2);
      if (near2 > r2) continue;
      if (far2 <= r2) {
        m.AddNode(moments[id], q);
      } else {
        ranges.push_back(node.begin);
        ranges.push_back(node.end);
      }
    }
    m.AddPointRanges(cloud, ranges, q, r2);
    ranges.clear();
    out[j] = FinishQuery(tree, query, options, m, &stack);
  }
}

void AllowAvx2ForTesting(bool allow) {
#if defined(ROUGHLABEL_P2P_AVX2)
  g_allow_avx2 = allow;
#else
  (void)allow;
#endif
}

std::vector<uint32_t> BlockStarts(const std::vector<uint64_t>& keys, int shift, size_t max_size) {
  std::vector<uint32_t> starts;
  for (size_t i = 0; i < keys.size(); ++i) {
    if (starts.empty() || (keys[i] >> shift) != (keys[i - 1] >> shift) ||
        i - starts.back() >= max_size) {
      starts.push_back(static_cast<uint32_t>(i));
    }
  }
  starts.push_back(static_cast<uint32_t>(keys.size()));
  return starts;
}

void ParallelChunks(size_t n, int num_threads, size_t chunk,
                    const std::function<void(size_t, size_t, BlockScratch*)>& fn) {
  std::vector<BlockScratch> scratch(ParallelWorkers(n, num_threads, chunk));
  for (BlockScratch& s : scratch) {
    s.stack.reserve(1024);
    s.candidates.reserve(1024);
  }
  ParallelFor(n, num_threads, chunk,
              [&](int worker, size_t begin, size_t end) { fn(begin, end, &scratch[worker]); });
}

}  // namespace roughlabel::pointcloud::internal
