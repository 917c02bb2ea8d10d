// Stereo depth (issue 18). Two uses:
//   build/bench/stereo_depth_bench --session DIR [--max_frames N] [--mode sgbm|hh|3way]
//     accuracy of `label`'s stereo depth (and of the depth topic, with --depth_output both)
//     against the simulator's noise-free range, by range bin (pipeline/stereo_accuracy.h);
//     scripts/stereo_depth_experiment.sh runs it.
//   build/bench/stereo_depth_bench
//     Google Benchmark of geometry::ComputeStereoDepth on a full 1024 x 544 textured pair.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <random>
#include <string>

#include "roughlabel/geometry/stereo_depth.h"
#include "roughlabel/pipeline/stereo_accuracy.h"

namespace {

void BM_StereoDepthFullFrame(benchmark::State& state) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> grey(0, 255);
  cv::Mat texture(544, 1024 + 30, CV_8UC1);
  for (int v = 0; v < texture.rows; ++v) {
    for (int u = 0; u < texture.cols; ++u) texture.at<uint8_t>(v, u) = grey(rng);
  }
  const cv::Mat left = texture.colRange(0, 1024).clone();
  const cv::Mat right = texture.colRange(30, 1054).clone();
  roughlabel::geometry::StereoMatcherOptions options;
  for (auto _ : state) {
    auto depth = roughlabel::geometry::ComputeStereoDepth(left, right, 600.0, 0.21, options);
    benchmark::DoNotOptimize(depth);
  }
}
BENCHMARK(BM_StereoDepthFullFrame)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  roughlabel::pipeline::StereoAccuracyOptions options;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--session") {
      options.session_dir = value;
    } else if (flag == "--max_frames") {
      options.max_frames = std::atoi(value.c_str());
    } else if (flag == "--mode") {
      options.matcher.mode = value;
    }
  }
  if (!options.session_dir.empty()) {
    auto report = roughlabel::pipeline::MeasureStereoAccuracy(options);
    if (!report.ok()) {
      std::cerr << "stereo_depth_bench: " << report.status().message() << "\n";
      return 1;
    }
    std::cout << roughlabel::pipeline::FormatStereoAccuracy(*report);
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
