// Point-to-plane roughness against hand-worked values and a brute-force double-precision
// reference (every pair tested, full iterative eigen solver) on varied clouds (SPEC §7).
#include "roughlabel/pointcloud/roughness.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "moment_tree.h"

namespace roughlabel::pointcloud {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Uniform in [lo, hi) from a seeded mt19937_64 (no std distributions: portable bytes).
struct Rng {
  explicit Rng(uint64_t seed) : gen(seed) {}
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(gen() >> 11) * (1.0 / 9007199254740992.0));
  }
  std::mt19937_64 gen;
};

// The literal definition: neighbours of q are the cloud points p (other than the query's own
// index, unless include_query) with dx*dx + dy*dy + dz*dz <= r*r.
double ReferenceOne(const std::vector<Eigen::Vector3d>& cloud, const Eigen::Vector3d& q, int qi,
                    const RoughnessOptions& o) {
  const double r2 = o.radius_m * o.radius_m;
  std::vector<Eigen::Vector3d> nb;
  for (size_t j = 0; j < cloud.size(); ++j) {
    if (static_cast<int>(j) == qi && !o.include_query) continue;
    if (!cloud[j].allFinite()) continue;
    const double dx = cloud[j].x() - q.x(), dy = cloud[j].y() - q.y(), dz = cloud[j].z() - q.z();
    if (dx * dx + dy * dy + dz * dz <= r2) nb.push_back(cloud[j]);
  }
  if (o.include_query && qi < 0) nb.push_back(q);
  if (nb.size() < 3) return kNaN;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : nb) c += p;
  c /= static_cast<double>(nb.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : nb) C += (p - c) * (p - c).transpose();
  C /= static_cast<double>(nb.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);  // iterative, not the closed form
  const Eigen::Vector3d l = es.eigenvalues();
  if (!(l[2] > 0.0) || !(l[1] > internal::kDegenerateRatio * l[2])) return kNaN;
  const Eigen::Vector3d n = es.eigenvectors().col(0);
  if (o.mode == P2PMode::kAbs) return std::abs(n.dot(q - c));
  double sum = 0, mx = 0;
  for (const auto& p : nb) {
    const double d = std::abs(n.dot(p - c));
    sum += d;
    mx = std::max(mx, d);
  }
  return o.mode == P2PMode::kMax ? mx : sum / static_cast<double>(nb.size());
}

std::vector<double> Reference(const std::vector<Eigen::Vector3d>& cloud,
                              const RoughnessOptions& o) {
  std::vector<double> out(cloud.size(), kNaN);
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (cloud[i].allFinite()) out[i] = ReferenceOne(cloud, cloud[i], static_cast<int>(i), o);
  }
  return out;
}

// Both NaN, or both finite within tol. Returns the number of values.
void ExpectAgree(const std::vector<double>& got, const std::vector<double>& want, double tol,
                 const std::string& what) {
  ASSERT_EQ(got.size(), want.size());
  int mismatches = 0, values = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    const bool ok =
        (std::isnan(got[i]) && std::isnan(want[i])) ||
        (!std::isnan(got[i]) && !std::isnan(want[i]) && std::abs(got[i] - want[i]) <= tol);
    if (!std::isnan(want[i])) ++values;
    if (!ok && ++mismatches <= 5) {
      ADD_FAILURE() << what << ": point " << i << " got " << got[i] << " want " << want[i];
    }
  }
  EXPECT_EQ(mismatches, 0) << what;
  EXPECT_GT(values, 0) << what << ": no values at all (test cloud too sparse?)";
}

std::vector<RoughnessOptions> AllOptions() {
  std::vector<RoughnessOptions> all;
  for (P2PMode mode : {P2PMode::kAbs, P2PMode::kMax, P2PMode::kMean}) {
    for (bool inc : {false, true}) {
      RoughnessOptions o;
      o.mode = mode;
      o.include_query = inc;
      o.num_threads = inc ? 2 : 1;
      all.push_back(o);
    }
  }
  return all;
}

void CheckCloud(const std::vector<Eigen::Vector3d>& cloud, const std::string& name,
                double radius = 0.2) {
  for (RoughnessOptions o : AllOptions()) {
    o.radius_m = radius;
    const std::string what =
        name + " mode=" + P2PModeName(o.mode) + (o.include_query ? " include_query" : "");
    ExpectAgree(ComputeRoughness(cloud, o), Reference(cloud, o), 1e-6, what);
  }
}

// --- hand-worked values ---------------------------------------------------------------------

// Square of corners (+-0.09, +-0.09, 0) and an apex q = (0, 0, 0.05) (index 4).
std::vector<Eigen::Vector3d> Pyramid() {
  return {{0.09, 0.09, 0}, {-0.09, 0.09, 0}, {0.09, -0.09, 0}, {-0.09, -0.09, 0}, {0, 0, 0.05}};
}

TEST(RoughnessTest, HandWorkedPyramidExcludingQuery) {
  RoughnessOptions o;  // r = 0.2: the apex sees the 4 corners, plane z = 0
  EXPECT_NEAR(ComputeRoughness(Pyramid(), o)[4], 0.05, 1e-12);  // eq. 3.9
  o.mode = P2PMode::kMax;
  EXPECT_NEAR(ComputeRoughness(Pyramid(), o)[4], 0.0, 1e-12);  // corners lie on the plane
  o.mode = P2PMode::kMean;
  EXPECT_NEAR(ComputeRoughness(Pyramid(), o)[4], 0.0, 1e-12);
}

TEST(RoughnessTest, HandWorkedPyramidIncludingQuery) {
  // 5 points: centroid z = 0.01; variances xx = yy = 0.00648, zz = 0.0004 -> normal z.
  RoughnessOptions o;
  o.include_query = true;
  EXPECT_NEAR(ComputeRoughness(Pyramid(), o)[4], 0.04, 1e-12);  // |0.05 - 0.01|
  o.mode = P2PMode::kMax;
  EXPECT_NEAR(ComputeRoughness(Pyramid(), o)[4], 0.04, 1e-12);  // the apex itself
  o.mode = P2PMode::kMean;
  EXPECT_NEAR(ComputeRoughness(Pyramid(), o)[4], (4 * 0.01 + 0.04) / 5, 1e-12);
}

TEST(RoughnessTest, FewerThanThreeNeighboursHasNoValue) {
  const std::vector<Eigen::Vector3d> three = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}};
  RoughnessOptions o;
  for (double v : ComputeRoughness(three, o)) EXPECT_TRUE(std::isnan(v));  // 2 neighbours each
  o.include_query = true;                                                  // 3 points each
  for (double v : ComputeRoughness(three, o)) EXPECT_NEAR(v, 0.0, 1e-12);
}

TEST(RoughnessTest, RadiusIsInclusive) {
  // 3-4-5 in sixteenths (exact in binary): the neighbours lie exactly at r = 5/16 from q.
  const std::vector<Eigen::Vector3d> cloud = {
      {0, 0, 0.25}, {0.1875, 0, 0}, {-0.1875, 0, 0}, {0, 0.1875, 0}, {0, -0.1875, 0}};
  RoughnessOptions o;
  o.radius_m = 0.3125;
  EXPECT_NEAR(ComputeRoughness(cloud, o)[0], 0.25, 1e-12);
  o.radius_m = std::nextafter(0.3125, 0.0);
  EXPECT_TRUE(std::isnan(ComputeRoughness(cloud, o)[0]));
}

TEST(RoughnessTest, CollinearAndCoincidentNeighbourhoodsHaveNoValue) {
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 6; ++i) line.emplace_back(0.03 * i, 0.01 * i, 0.02 * i);
  for (double v : ComputeRoughness(line, RoughnessOptions())) EXPECT_TRUE(std::isnan(v));
  const std::vector<Eigen::Vector3d> same(5, Eigen::Vector3d(1, 2, 3));
  for (double v : ComputeRoughness(same, RoughnessOptions())) EXPECT_TRUE(std::isnan(v));
}

TEST(RoughnessTest, NonFinitePointsAreNotInTheCloud) {
  std::vector<Eigen::Vector3d> cloud = Pyramid();
  cloud.emplace_back(kNaN, 0, 0);
  cloud.emplace_back(0, std::numeric_limits<double>::infinity(), 0);
  const std::vector<double> v = ComputeRoughness(cloud, RoughnessOptions());
  EXPECT_NEAR(v[4], 0.05, 1e-12);
  EXPECT_TRUE(std::isnan(v[5]));
  EXPECT_TRUE(std::isnan(v[6]));
}

TEST(RoughnessTest, BadRadiusGivesNoValuesAndAnError) {
  RoughnessOptions o;
  o.radius_m = 0.0;
  EXPECT_FALSE(o.Check().ok());
  for (double v : ComputeRoughness(Pyramid(), o)) EXPECT_TRUE(std::isnan(v));
  o.radius_m = kNaN;
  EXPECT_FALSE(o.Check().ok());
  o.radius_m = 0.2;
  o.num_threads = -1;
  EXPECT_FALSE(o.Check().ok());
}

TEST(RoughnessTest, Table32Classes) {
  EXPECT_EQ(P2PClass(0.0), 0);
  EXPECT_EQ(P2PClass(0.0399), 0);
  EXPECT_EQ(P2PClass(0.04), 1);
  EXPECT_EQ(P2PClass(0.0699), 1);
  EXPECT_EQ(P2PClass(0.07), 2);
  EXPECT_EQ(P2PClass(0.0899), 2);
  EXPECT_EQ(P2PClass(0.09), 3);
  EXPECT_EQ(P2PClass(5.0), 3);
  EXPECT_EQ(P2PClass(kNaN), -1);
  EXPECT_EQ(P2PClass(-0.01), -1);
}

TEST(RoughnessTest, ParsesModes) {
  EXPECT_EQ(ParseP2PMode("abs").value(), P2PMode::kAbs);
  EXPECT_EQ(ParseP2PMode("max").value(), P2PMode::kMax);
  EXPECT_EQ(ParseP2PMode("mean").value(), P2PMode::kMean);
  EXPECT_FALSE(ParseP2PMode("median").ok());
  EXPECT_NE(ParseP2PMode("Abs").status().message().find("abs, max or mean"), std::string::npos);
}

TEST(RoughnessTest, EmptyTinyAndHugeClouds) {
  RoughnessOptions o;
  EXPECT_TRUE(ComputeRoughness({}, o).empty());
  EXPECT_TRUE(std::isnan(ComputeRoughness({{1, 2, 3}}, o)[0]));
  o.num_threads = 0;  // all cores
  std::vector<Eigen::Vector3d> cloud = Pyramid();
  for (auto& p : cloud) p += Eigen::Vector3d(3e7, -2e7, 1e6);  // voxel keys must not overflow
  cloud.emplace_back(-4e7, 5e7, 0);                            // and a very distant point
  const std::vector<double> v = ComputeRoughness(cloud, o);
  EXPECT_NEAR(v[4], 0.05, 1e-6);
  EXPECT_TRUE(std::isnan(v[5]));
}

// The most points that share one voxel key.
size_t LargestVoxel(const std::vector<Eigen::Vector3d>& cloud, double radius_m) {
  std::vector<uint32_t> finite;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = -lo;
  for (size_t i = 0; i < cloud.size(); ++i) {
    finite.push_back(static_cast<uint32_t>(i));
    lo = lo.cwiseMin(cloud[i]);
    hi = hi.cwiseMax(cloud[i]);
  }
  std::vector<uint64_t> keys = internal::VoxelKeys(cloud, finite, lo, hi, radius_m);
  std::sort(keys.begin(), keys.end());
  size_t largest = 0;
  for (size_t i = 0; i < keys.size();) {
    size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    largest = std::max(largest, j - i);
    i = j;
  }
  return largest;
}

// One point 1e12 m away made the voxel grid span it: every other point fell into one voxel
// (one leaf) and each query tested all of them (quadratic). Voxels stay r / 4 now.
TEST(RoughnessTest, AFarOutlierDoesNotPutTheCloudIntoOneVoxel) {
  Rng rng(11);
  std::vector<Eigen::Vector3d> cloud;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 60; ++j)
      cloud.emplace_back(0.02 * i, 0.02 * j, 0.01 * std::sin(i) + rng.Uniform(-0.003, 0.003));
  const size_t normal = LargestVoxel(cloud, 0.2);
  EXPECT_LE(normal, 16u);  // (0.05 / 0.02)^2 points a voxel
  for (const Eigen::Vector3d& far : {Eigen::Vector3d(1e12, 0, 0), Eigen::Vector3d(0, -1e12, 1e12),
                                     Eigen::Vector3d(1.7e308, -1.7e308, 1e300)}) {
    std::vector<Eigen::Vector3d> with = cloud;
    with.push_back(far);
    EXPECT_EQ(LargestVoxel(with, 0.2), normal) << far.transpose();
  }
  std::vector<Eigen::Vector3d> with = cloud;
  with.emplace_back(1e12, 0, 0);
  CheckCloud(with, "far outlier");
  // Values of the other points unchanged; the outlier has none.
  const std::vector<double> a = ComputeRoughness(cloud, RoughnessOptions());
  const std::vector<double> b = ComputeRoughness(with, RoughnessOptions());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-12) << i;
  EXPECT_TRUE(std::isnan(b.back()));
}

// --- unorganized clouds against the reference ------------------------------------------------

TEST(RoughnessReferenceTest, FlatGridWithBorderlineDistances) {
  std::vector<Eigen::Vector3d> cloud;  // spacing 0.05: many neighbours at exactly r = 0.2
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) cloud.emplace_back(0.05 * i, 0.05 * j, 0.0);
  CheckCloud(cloud, "flat grid");
}

TEST(RoughnessReferenceTest, SlopedNoisyPlane) {
  Rng rng(1);
  std::vector<Eigen::Vector3d> cloud;
  for (int i = 0; i < 1500; ++i) {
    const double x = rng.Uniform(-1, 1), y = rng.Uniform(-1, 1);
    cloud.emplace_back(x, y, 0.3 * x - 0.2 * y + rng.Uniform(-0.01, 0.01));
  }
  CheckCloud(cloud, "sloped");
}

TEST(RoughnessReferenceTest, StepsHolesAndFewNeighbours) {
  Rng rng(2);
  std::vector<Eigen::Vector3d> cloud;
  for (int i = 0; i < 1500; ++i) {
    const double x = rng.Uniform(-1, 1), y = rng.Uniform(-1, 1);
    if (x * x + y * y < 0.15) continue;                                 // a hole
    const double z = (x > 0.2 ? 0.12 : 0.0) + (y > 0.5 ? -0.07 : 0.0);  // two steps
    cloud.emplace_back(x, y, z + rng.Uniform(-0.003, 0.003));
  }
  for (int i = 0; i < 60; ++i) {  // sparse outliers with 0-4 neighbours
    cloud.emplace_back(rng.Uniform(3, 6), rng.Uniform(3, 6), rng.Uniform(0, 0.3));
  }
  CheckCloud(cloud, "steps+holes");
}

TEST(RoughnessReferenceTest, DuplicatesAndRoughBlob) {
  Rng rng(3);
  std::vector<Eigen::Vector3d> cloud;
  for (int i = 0; i < 700; ++i) {
    const Eigen::Vector3d p(rng.Uniform(-0.6, 0.6), rng.Uniform(-0.6, 0.6), rng.Uniform(-0.1, 0.1));
    cloud.push_back(p);
    if (i % 3 == 0) cloud.push_back(p);  // exact duplicates
  }
  for (int i = 0; i < 20; ++i) cloud.emplace_back(0.1, 0.1, 0.05);  // a pile of one point
  CheckCloud(cloud, "duplicates");
}

TEST(RoughnessReferenceTest, FarPointsWithLargeZ) {
  Rng rng(4);
  std::vector<Eigen::Vector3d> cloud;
  for (int i = 0; i < 1000; ++i) {  // a rough patch 1 km away, plus one near the origin
    const double x = rng.Uniform(-1, 1), y = rng.Uniform(-1, 1);
    cloud.emplace_back(1000.0 + x, 2000.0 + y, 1000.0 + 0.1 * x + rng.Uniform(-0.02, 0.02));
  }
  for (int i = 0; i < 300; ++i) {
    cloud.emplace_back(rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5), rng.Uniform(2, 2.05));
  }
  CheckCloud(cloud, "far");
}

TEST(RoughnessReferenceTest, OtherRadii) {
  Rng rng(5);
  std::vector<Eigen::Vector3d> cloud;
  for (int i = 0; i < 1200; ++i) {
    const double x = rng.Uniform(-1, 1), y = rng.Uniform(-1, 1);
    cloud.emplace_back(x, y, 0.05 * std::sin(7 * x) * std::cos(5 * y) + rng.Uniform(0, 0.01));
  }
  CheckCloud(cloud, "r=0.07", 0.07);
  CheckCloud(cloud, "r=0.5", 0.5);
}

TEST(RoughnessReferenceTest, WithoutAvx2) {  // the SSE2 / scalar loops of other CPUs
  internal::AllowAvx2ForTesting(false);
  Rng rng(6);
  std::vector<Eigen::Vector3d> cloud;
  for (int i = 0; i < 1200; ++i) {
    const double x = rng.Uniform(-1, 1), y = rng.Uniform(-1, 1);
    cloud.emplace_back(x, y, (x > 0.1 ? 0.1 : 0.0) + rng.Uniform(-0.01, 0.01));
  }
  CheckCloud(cloud, "no avx2");
  internal::AllowAvx2ForTesting(true);
}

// --- organized clouds ------------------------------------------------------------------------

struct Frame {
  cv::Mat depth, query, neighbor;
  PinholeCamera K;
};

// A tilted, bumpy ground with a box on it (depth steps), holes (NaN and 0) and a trapezoid
// query mask; a wide field of view so the search window matters off-axis.
Frame MakeFrame(int W, int H, double f, uint64_t seed) {
  Rng rng(seed);
  Frame fr;
  fr.K = {W, H, f, f, W / 2.0 - 0.5, H / 2.0 - 0.3};
  fr.depth.create(H, W, CV_32FC1);
  fr.query = cv::Mat::zeros(H, W, CV_8UC1);
  fr.neighbor = cv::Mat::zeros(H, W, CV_8UC1);
  const double cam_h = 1.0;  // camera 1 m above a ground plane, looking slightly down
  const double pitch = 0.35;
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const Eigen::Vector3d ray((u - fr.K.cx) / f, (v - fr.K.cy) / f, 1.0);
      // Camera y down; ground at height -cam_h in a frame pitched by `pitch`.
      const double down = std::cos(pitch) * ray.y() + std::sin(pitch) * ray.z();
      float z = std::numeric_limits<float>::quiet_NaN();
      if (down > 0.05) {
        double t = cam_h / down;
        const double bump = 0.03 * std::sin(9 * u / f) + rng.Uniform(-0.01, 0.01);
        t *= 1.0 + bump;
        if (u > W / 2 && u < W / 2 + W / 8 && v > H / 2) t *= 0.85;  // a box: depth step
        z = static_cast<float>(t);
      }
      if (rng.Uniform(0, 1) < 0.03) z = 0.0f;  // holes
      if (rng.Uniform(0, 1) < 0.02) z = std::numeric_limits<float>::quiet_NaN();
      fr.depth.at<float>(v, u) = z;
      const int half = W / 4 + (v - H / 3) * W / (2 * H);  // trapezoid, wider at the bottom
      const bool labeled = v >= H / 3 && std::abs(u - W / 2) <= half;
      fr.query.at<uint8_t>(v, u) = labeled;
      fr.neighbor.at<uint8_t>(v, u) = labeled;
    }
  }
  return fr;
}

// Brute force over the back-projected pixels.
cv::Mat ReferenceOrganized(const Frame& fr, const RoughnessOptions& o) {
  std::vector<Eigen::Vector3d> cloud;
  std::vector<int> cloud_pix;
  const int W = fr.depth.cols, H = fr.depth.rows;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const float z = fr.depth.at<float>(v, u);
      if (std::isfinite(z) && z > 0 && fr.neighbor.at<uint8_t>(v, u)) {
        cloud.push_back(BackProject(u, v, z, fr.K));
        cloud_pix.push_back(v * W + u);
      }
    }
  std::vector<int> index_of(W * H, -1);
  for (size_t i = 0; i < cloud_pix.size(); ++i) index_of[cloud_pix[i]] = static_cast<int>(i);
  cv::Mat out(H, W, CV_32FC1, cv::Scalar(kNaN));
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const float z = fr.depth.at<float>(v, u);
      if (!(std::isfinite(z) && z > 0) || !fr.query.at<uint8_t>(v, u)) continue;
      out.at<float>(v, u) = static_cast<float>(
          ReferenceOne(cloud, BackProject(u, v, z, fr.K), index_of[v * W + u], o));
    }
  return out;
}

void CheckFrame(const Frame& fr, const std::string& name) {
  for (const RoughnessOptions& o : AllOptions()) {
    const std::string what =
        name + " mode=" + P2PModeName(o.mode) + (o.include_query ? " include_query" : "");
    StatusOr<cv::Mat> got = ComputeOrganizedRoughness(fr.depth, fr.K, fr.query, fr.neighbor, o);
    ASSERT_TRUE(got.ok()) << got.status().message();
    const cv::Mat want = ReferenceOrganized(fr, o);
    std::vector<double> g(got->begin<float>(), got->end<float>());
    std::vector<double> w(want.begin<float>(), want.end<float>());
    ExpectAgree(g, w, 2e-6, what);  // float output: 1e-6 m plus the float rounding
  }
}

TEST(OrganizedRoughnessTest, MatchesReferenceWithLabeledNeighbours) {
  CheckFrame(MakeFrame(64, 48, 40.0, 7), "frame f=40");
}

TEST(OrganizedRoughnessTest, MatchesReferenceWithAllValidNeighboursWideAngle) {
  Frame fr = MakeFrame(72, 40, 22.0, 8);  // ~120 degree field of view
  fr.neighbor.setTo(1);                   // --p2p_neighbors=all_valid
  CheckFrame(fr, "frame all_valid f=22");
}

TEST(OrganizedRoughnessTest, MatchesReferenceWithoutAvx2) {
  internal::AllowAvx2ForTesting(false);
  CheckFrame(MakeFrame(48, 36, 35.0, 12), "frame no avx2");
  internal::AllowAvx2ForTesting(true);
}

TEST(OrganizedRoughnessTest, QueryOutsideTheNeighbourMask) {
  Frame fr = MakeFrame(48, 36, 30.0, 9);
  fr.query.setTo(0);
  fr.query(cv::Rect(0, 20, 48, 4)).setTo(1);
  fr.neighbor.setTo(0);
  fr.neighbor(cv::Rect(0, 14, 48, 22)).setTo(1);
  fr.neighbor(cv::Rect(10, 21, 5, 1)).setTo(0);  // some queries are not cloud points
  CheckFrame(fr, "query outside neighbours");
}

TEST(OrganizedRoughnessTest, NoValidDepthOrEmptyMasksGiveAllNaN) {
  Frame fr = MakeFrame(24, 16, 20.0, 3);
  cv::Mat none = cv::Mat::zeros(fr.depth.size(), CV_8UC1);
  for (const cv::Mat& depth : {fr.depth, cv::Mat(fr.depth.size(), CV_32FC1, cv::Scalar(kNaN)),
                               cv::Mat(fr.depth.size(), CV_32FC1, cv::Scalar(0))}) {
    for (int which = 0; which < 2; ++which) {
      if (depth.data == fr.depth.data && which == 0) continue;  // the normal case has values
      const cv::Mat& q = which ? none : fr.query;
      StatusOr<cv::Mat> got = ComputeOrganizedRoughness(depth, fr.K, q, fr.neighbor, {});
      ASSERT_TRUE(got.ok());
      EXPECT_EQ(cv::countNonZero(*got == *got), 0);  // NaN != NaN: every pixel is NaN
    }
  }
}

TEST(OrganizedRoughnessTest, RejectsBadInputs) {
  const Frame fr = MakeFrame(16, 12, 20.0, 1);
  RoughnessOptions o;
  EXPECT_FALSE(ComputeOrganizedRoughness(cv::Mat(), fr.K, fr.query, fr.neighbor, o).ok());
  cv::Mat d16;
  fr.depth.convertTo(d16, CV_16UC1);
  EXPECT_FALSE(ComputeOrganizedRoughness(d16, fr.K, fr.query, fr.neighbor, o).ok());
  EXPECT_FALSE(
      ComputeOrganizedRoughness(fr.depth, fr.K, fr.query(cv::Rect(0, 0, 8, 8)), fr.neighbor, o)
          .ok());
  PinholeCamera bad = fr.K;
  bad.fx = 0;
  EXPECT_FALSE(ComputeOrganizedRoughness(fr.depth, bad, fr.query, fr.neighbor, o).ok());
  o.radius_m = -1;
  EXPECT_FALSE(ComputeOrganizedRoughness(fr.depth, fr.K, fr.query, fr.neighbor, o).ok());
}

TEST(OrganizedRoughnessTest, OutputIsNaNOutsideTheQueryMask) {
  const Frame fr = MakeFrame(40, 30, 30.0, 2);
  StatusOr<cv::Mat> got =
      ComputeOrganizedRoughness(fr.depth, fr.K, fr.query, fr.neighbor, RoughnessOptions());
  ASSERT_TRUE(got.ok());
  EXPECT_EQ(got->type(), CV_32FC1);
  int values = 0;
  for (int v = 0; v < 30; ++v)
    for (int u = 0; u < 40; ++u) {
      const float x = got->at<float>(v, u);
      if (!fr.query.at<uint8_t>(v, u)) {
        EXPECT_TRUE(std::isnan(x));
      }
      if (!std::isnan(x)) ++values;
    }
  EXPECT_GT(values, 100);
}

}  // namespace
}  // namespace roughlabel::pointcloud
