// Point-to-plane roughness speed (issue 4): ours (organized depth frame and unorganized cloud)
// against PCL's KdTreeFLANN::radiusSearch + pcl::computePointNormal, on the same synthetic
// 1024x544 ground frame (camera 2 m up, bottom 300 rows labeled as a 725 -> 275 px trapezoid,
// ~150 k points, r = 0.2 m). CloudCompare is timed by scripts/bench_p2p.sh on the .asc this
// program writes with --write_asc=PATH.
//
// Every benchmark runs one full pass per repetition (manual time); at the end the medians and
// the ratios are printed. PCL is slow, so it runs on every --pcl_stride-th query (default 8,
// spread over the whole frame) and is compared per query.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "roughlabel/io/cloud_io.h"
#include "roughlabel/pointcloud/roughness.h"

#ifdef ROUGHLABEL_HAVE_PCL
#include <pcl/features/normal_3d.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#endif

namespace {

using roughlabel::PinholeCamera;
using roughlabel::pointcloud::ComputeOrganizedRoughness;
using roughlabel::pointcloud::ComputeRoughness;
using roughlabel::pointcloud::RoughnessOptions;

constexpr double kRadius = 0.2;
int g_pcl_stride = 8;

// Deterministic value noise in [-1, 1] (hash of an integer lattice, bilinear).
double Hash(int64_t i, int64_t j) {
  uint64_t h = static_cast<uint64_t>(i) * 0x9E3779B97F4A7C15ULL ^
               (static_cast<uint64_t>(j) + 0x632BE59BD9B4E019ULL) * 0xBF58476D1CE4E5B9ULL;
  h ^= h >> 31;
  h *= 0x94D049BB133111EBULL;
  h ^= h >> 29;
  return static_cast<double>(h >> 11) / 4503599627370496.0 - 1.0;
}
double Noise(double x, double y, double cell) {
  const double fx = x / cell, fy = y / cell;
  const int64_t i = static_cast<int64_t>(std::floor(fx)), j = static_cast<int64_t>(std::floor(fy));
  const double a = fx - i, b = fy - j;
  return (1 - a) * (1 - b) * Hash(i, j) + a * (1 - b) * Hash(i + 1, j) +
         (1 - a) * b * Hash(i, j + 1) + a * b * Hash(i + 1, j + 1);
}

struct Frame {
  cv::Mat depth, mask;
  PinholeCamera K{1024, 544, 600.0, 600.0, 512.0, 272.0};
  std::vector<Eigen::Vector3d> points;  // labeled pixels, row-major
};

// Camera 2 m above rough ground (bumps of a few cm at 0.1-1 m scales, stones, sensor noise),
// pitched 20 degrees down; labeled: the bottom 300 rows, 725 px wide at the bottom row to
// 275 px at the top, centred.
const Frame& GroundFrame() {
  static const Frame frame = [] {
    Frame f;
    const int W = 1024, H = 544;
    const double cam_h = 2.0, pitch = 20.0 * M_PI / 180.0;
    f.depth.create(H, W, CV_32FC1);
    f.mask = cv::Mat::zeros(H, W, CV_8UC1);
    for (int v = 0; v < H; ++v) {
      for (int u = 0; u < W; ++u) {
        const double dx = (u - f.K.cx) / f.K.fx, dy = (v - f.K.cy) / f.K.fy;
        const double down = std::cos(pitch) * dy + std::sin(pitch);
        if (down <= 0.02) {
          f.depth.at<float>(v, u) = std::numeric_limits<float>::quiet_NaN();
          continue;
        }
        const double t0 = cam_h / down;
        const double fwd = t0 * (std::cos(pitch) - std::sin(pitch) * dy), lat = t0 * dx;
        const double height = 0.04 * Noise(lat, fwd, 0.9) + 0.025 * Noise(lat, fwd, 0.3) +
                              0.012 * Noise(lat, fwd, 0.08) +
                              0.05 * std::max(0.0, Noise(lat, fwd, 0.25) - 0.6);
        const double t = (cam_h - height) / down * (1.0 + 0.0005 * Hash(u, v + 7919));
        f.depth.at<float>(v, u) = static_cast<float>(t);
      }
    }
    for (int i = 0; i < 300; ++i) {
      const int v = H - 1 - i;
      const int half = 362 - (i * (362 - 137)) / 299;
      for (int u = std::max(0, 512 - half); u <= std::min(W - 1, 512 + half); ++u) {
        f.mask.at<uint8_t>(v, u) = 1;
      }
    }
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u)
        if (f.mask.at<uint8_t>(v, u) && std::isfinite(f.depth.at<float>(v, u))) {
          f.points.push_back(
              roughlabel::pointcloud::BackProject(u, v, f.depth.at<float>(v, u), f.K));
        }
    return f;
  }();
  return frame;
}

// name -> wall / process-CPU seconds of each repetition, and the number of queries it covered.
// The machine this was written on is shared, so single-thread ratios use CPU time (the work
// done); wall time is printed too and is what the two-thread scaling is about.
std::map<std::string, std::vector<double>>& Times() {
  static std::map<std::string, std::vector<double>> t;
  return t;
}
std::map<std::string, std::vector<double>>& CpuTimes() {
  static std::map<std::string, std::vector<double>> t;
  return t;
}
double ProcessCpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
std::map<std::string, size_t>& Queries() {
  static std::map<std::string, size_t> q;
  return q;
}

template <typename F>
void TimeIt(benchmark::State& state, const std::string& name, size_t queries, F&& work) {
  for (auto _ : state) {
    const double c0 = ProcessCpuSeconds();
    const auto t0 = std::chrono::steady_clock::now();
    work();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CpuTimes()[name].push_back(ProcessCpuSeconds() - c0);
    state.SetIterationTime(s);
    Times()[name].push_back(s);
  }
  Queries()[name] = queries;
  state.counters["queries"] = static_cast<double>(queries);
}

void BM_OursOrganized(benchmark::State& state) {
  const Frame& f = GroundFrame();
  RoughnessOptions o;
  o.radius_m = kRadius;
  o.num_threads = static_cast<int>(state.range(0));
  TimeIt(state, "ours_organized_" + std::to_string(o.num_threads) + "t", f.points.size(), [&] {
    auto out = ComputeOrganizedRoughness(f.depth, f.K, f.mask, f.mask, o);
    benchmark::DoNotOptimize(out.value().data);
  });
}

void BM_OursUnorganized(benchmark::State& state) {
  const Frame& f = GroundFrame();
  RoughnessOptions o;
  o.radius_m = kRadius;
  o.num_threads = static_cast<int>(state.range(0));
  TimeIt(state, "ours_unorganized_" + std::to_string(o.num_threads) + "t", f.points.size(), [&] {
    auto out = ComputeRoughness(f.points, o);
    benchmark::DoNotOptimize(out.data());
  });
}

#ifdef ROUGHLABEL_HAVE_PCL
// The usual PCL recipe: kd-tree, radius search, PCA plane (pcl::computePointNormal), distance.
void BM_PclKdTreeNormal(benchmark::State& state) {
  const Frame& f = GroundFrame();
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : f.points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  size_t queries = 0;
  for (size_t i = 0; i < f.points.size(); i += g_pcl_stride) ++queries;
  std::vector<float> pcl_values;
  TimeIt(state, "pcl_kdtree_normal_1t", queries, [&] {
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    tree.setInputCloud(cloud);
    std::vector<int> idx;
    std::vector<float> d2;
    pcl_values.clear();
    for (size_t i = 0; i < f.points.size(); i += g_pcl_stride) {
      tree.radiusSearch((*cloud)[i], kRadius, idx, d2);
      idx.erase(std::remove(idx.begin(), idx.end(), static_cast<int>(i)), idx.end());
      float value = std::numeric_limits<float>::quiet_NaN();
      if (idx.size() >= 3) {
        Eigen::Vector4f plane;
        float curvature;
        pcl::computePointNormal(*cloud, idx, plane, curvature);
        value = std::abs(plane.head<3>().dot((*cloud)[i].getVector3fMap()) + plane[3]);
      }
      pcl_values.push_back(value);
    }
    benchmark::DoNotOptimize(pcl_values.data());
  });
  // Agreement with ours on the same queries (PCL computes in float).
  RoughnessOptions o;
  o.radius_m = kRadius;
  const std::vector<double> ours = ComputeRoughness(f.points, o);
  double max_diff = 0;
  size_t k = 0, both = 0;
  for (size_t i = 0; i < f.points.size(); i += g_pcl_stride, ++k) {
    if (std::isnan(ours[i]) || std::isnan(pcl_values[k])) continue;
    ++both;
    max_diff = std::max(max_diff, std::abs(ours[i] - pcl_values[k]));
  }
  state.counters["max_abs_diff_vs_ours_m"] = max_diff;
  std::printf("PCL agreement: %zu queries with values, max |pcl - ours| = %.3g m\n", both,
              max_diff);
}
BENCHMARK(BM_PclKdTreeNormal)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
#endif

BENCHMARK(BM_OursOrganized)
    ->Arg(1)
    ->Arg(2)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OursUnorganized)
    ->Arg(1)
    ->Arg(2)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void PrintSummary() {
  const Frame& f = GroundFrame();
  std::printf("\nCloud: 1024x544 ground frame, %zu labeled points, r = %.2f m, %d reps (medians)\n",
              f.points.size(), kRadius, static_cast<int>(Times().begin()->second.size()));
  std::map<std::string, double> wall_us, cpu_us;  // per query
  for (const auto& [name, times] : Times()) {
    const size_t q = Queries()[name];
    wall_us[name] = Median(times) / q * 1e6;
    cpu_us[name] = Median(CpuTimes()[name]) / q * 1e6;
    std::printf(
        "P2P_RESULT %-22s queries %7zu  cpu %.3f us/query  wall %.3f us/query  full frame: cpu "
        "%.3f s wall %.3f s\n",
        name.c_str(), q, cpu_us[name], wall_us[name], cpu_us[name] * f.points.size() * 1e-6,
        wall_us[name] * f.points.size() * 1e-6);
  }
  auto ratio = [](std::map<std::string, double>& t, const char* what, const std::string& base,
                  const std::string& ours) {
    if (t.count(base) && t.count(ours)) {
      std::printf("P2P_RATIO %-4s %s / %s = %.1fx\n", what, base.c_str(), ours.c_str(),
                  t[base] / t[ours]);
    }
  };
  ratio(cpu_us, "cpu", "pcl_kdtree_normal_1t", "ours_organized_1t");
  ratio(cpu_us, "cpu", "pcl_kdtree_normal_1t", "ours_unorganized_1t");
  ratio(wall_us, "wall", "pcl_kdtree_normal_1t", "ours_organized_1t");
  ratio(wall_us, "wall", "pcl_kdtree_normal_1t", "ours_unorganized_1t");
  ratio(wall_us, "wall", "ours_organized_1t", "ours_organized_2t");
  ratio(wall_us, "wall", "ours_unorganized_1t", "ours_unorganized_2t");
}

}  // namespace

int main(int argc, char** argv) {
  std::string write_asc;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--write_asc=", 12) == 0) {
      write_asc = argv[i] + 12;
    } else if (std::strncmp(argv[i], "--pcl_stride=", 13) == 0) {
      g_pcl_stride = std::max(1, std::atoi(argv[i] + 13));
    } else {
      args.push_back(argv[i]);
    }
  }
  int n = static_cast<int>(args.size());
  if (!write_asc.empty()) {
    const auto st = roughlabel::io::WriteXyzText(write_asc, GroundFrame().points);
    if (!st.ok()) {
      std::fprintf(stderr, "p2p_bench: %s\n", st.message().c_str());
      return 1;
    }
    std::printf("wrote %zu points to %s\n", GroundFrame().points.size(), write_asc.c_str());
  }
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  GroundFrame();  // build outside the timings
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (!Times().empty()) PrintSummary();
  return 0;
}
