// AccumulateConfusion on a 1024x544 label pair against two baselines in the same process:
// a naive Mat::at loop (what the first version did) and OpenCV's vectorised compare +
// countNonZero (a memory-bound lower bound that computes only global accuracy).
// Run: build/bench/evaluation_bench  (prints the ratios at the end)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <ctime>
#include <opencv2/core.hpp>
#include <random>

#include "roughlabel/evaluation/confusion.h"

namespace {

using roughlabel::evaluation::AccumulateConfusion;
using roughlabel::evaluation::ConfusionMatrix;

struct Pair {
  cv::Mat gt, pred;
};

const Pair& TestPair() {
  static const Pair pair = [] {
    Pair p{cv::Mat(544, 1024, CV_8UC1), cv::Mat(544, 1024, CV_8UC1)};
    std::mt19937_64 rng(1);
    for (int r = 0; r < 544; ++r) {
      for (int c = 0; c < 1024; ++c) {
        const bool labeled = r >= 244 && c >= 150 && c < 874;  // the label rows
        p.gt.at<uint8_t>(r, c) = labeled ? static_cast<uint8_t>(rng() % 4) : 4;
        p.pred.at<uint8_t>(r, c) = static_cast<uint8_t>(rng() % 5);
      }
    }
    return p;
  }();
  return pair;
}

int64_t NaiveCount(const Pair& p) {
  int64_t n[4][5] = {};
  for (int r = 0; r < p.gt.rows; ++r) {
    for (int c = 0; c < p.gt.cols; ++c) {
      const int g = p.gt.depth() == CV_8U ? p.gt.at<uint8_t>(r, c) : p.gt.at<uint16_t>(r, c);
      const int q = p.pred.depth() == CV_8U ? p.pred.at<uint8_t>(r, c) : p.pred.at<uint16_t>(r, c);
      if (g == 4) continue;
      ++n[g][q];
    }
  }
  return n[0][0] + n[1][1] + n[2][2] + n[3][3];
}

int64_t OpenCvCount(const Pair& p) {
  cv::Mat equal;
  cv::compare(p.gt, p.pred, equal, cv::CMP_EQ);
  return cv::countNonZero(equal);
}

int64_t Ours(const Pair& p) {
  ConfusionMatrix m(4);
  auto counts = AccumulateConfusion(p.gt, p.pred, {}, &m);
  return counts.ok() ? counts->correct : -1;
}

void BM_AccumulateConfusion(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(Ours(TestPair()));
}
void BM_NaiveAtLoop(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(NaiveCount(TestPair()));
}
void BM_OpenCvCompare(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(OpenCvCount(TestPair()));
}
BENCHMARK(BM_AccumulateConfusion);
BENCHMARK(BM_NaiveAtLoop);
BENCHMARK(BM_OpenCvCompare);

template <typename F>
double SecondsPerCall(F f) {
  const int reps = 200;
  int64_t sink = 0;
  // Process CPU time: the build machine is shared, wall time is not meaningful there.
  const std::clock_t t0 = std::clock();
  for (int i = 0; i < reps; ++i) sink += f(TestPair());
  const std::clock_t t1 = std::clock();
  benchmark::DoNotOptimize(sink);
  return static_cast<double>(t1 - t0) / CLOCKS_PER_SEC / reps;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  const double ours = SecondsPerCall(Ours);
  const double naive = SecondsPerCall(NaiveCount);
  const double opencv = SecondsPerCall(OpenCvCount);
  const double pixels = 1024.0 * 544.0;
  std::printf(
      "AccumulateConfusion (CPU time): %.2f ns/pixel; naive at<> loop / ours = %.2fx; "
      "ours / OpenCV compare (global accuracy only) = %.2fx\n",
      ours / pixels * 1e9, naive / ours, ours / opencv);
  return 0;
}
