// Simulator speed: world generation, rendering a 1024x544 frame, stereo depth noise, the
// point-to-plane truth, against a baseline of ONE height look-up per pixel (the least any
// height-map renderer does). Run: build/bench/sim_bench (prints the ratios at the end).
// End to end: `time roughlabel simulate --out /tmp/s --duration_s 20 --threads 2`.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <ctime>

#include "roughlabel/sim/simulator.h"

namespace roughlabel::sim {
namespace {

SimulatorOptions Options() {
  SimulatorOptions o;
  o.drive.duration_s = 6.0;
  return o;
}

const Scenario& TheScenario() {
  static const Scenario* scenario = new Scenario(BuildScenario(Options()).value());
  return *scenario;
}

const CameraFrameTime& Frame() { return TheScenario().frames[40]; }

Eigen::Isometry3d WorldFromCam() {
  const Scenario& sc = TheScenario();
  return sc.vehicle.WorldFromRobot(Frame().capture_s) * sc.true_rig.cam_from_robot.inverse();
}

// Baseline: per pixel, the ray direction and one height look-up at a point 10 m along it.
double Baseline() {
  const Scenario& sc = TheScenario();
  const PinholeCamera& K = Options().camera;
  const Eigen::Isometry3d T = WorldFromCam();
  double sum = 0.0;
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const Eigen::Vector3d p =
          T * Eigen::Vector3d((u - K.cx) / K.fx * 10, (v - K.cy) / K.fy * 10, 10);
      sum += sc.world.Height(p.x(), p.y());
    }
  }
  return sum;
}

double Render(const Renderer& renderer) {
  return renderer.Render(WorldFromCam()).depth.at<float>(500, 500);
}

void BM_BaselineOneLookupPerPixel(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(Baseline());
}
void BM_RenderFrame(benchmark::State& state) {
  Renderer renderer(TheScenario().world, Options().camera, RenderOptions());
  for (auto _ : state) benchmark::DoNotOptimize(Render(renderer));
}
void BM_StereoDepth(benchmark::State& state) {
  Renderer renderer(TheScenario().world, Options().camera, RenderOptions());
  const cv::Mat depth = renderer.Render(WorldFromCam()).depth;
  Rng rng(1);
  for (auto _ : state) {
    benchmark::DoNotOptimize(MakeStereoDepth(depth, 600.0, DepthNoiseOptions(), rng).data);
  }
}
void BM_TruthClassImage(benchmark::State& state) {
  Renderer renderer(TheScenario().world, Options().camera, RenderOptions());
  const cv::Mat depth = renderer.Render(WorldFromCam()).depth;
  for (auto _ : state) {
    TerrainRoughness roughness(TheScenario().world, 0.2);  // cold cache: the first frame
    benchmark::DoNotOptimize(
        TruthClassImage(depth, Options().camera, WorldFromCam(), 300, &roughness).data);
  }
}
void BM_BuildScenario6s(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(BuildScenario(Options()).value().imu.size());
}
BENCHMARK(BM_BaselineOneLookupPerPixel)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StereoDepth)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TruthClassImage)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildScenario6s)->Unit(benchmark::kMillisecond)->Iterations(2);

template <typename F>
double CpuSeconds(F f, int reps) {
  const std::clock_t t0 = std::clock();
  for (int i = 0; i < reps; ++i) benchmark::DoNotOptimize(f());
  return static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC / reps;
}

}  // namespace
}  // namespace roughlabel::sim

int main(int argc, char** argv) {
  using namespace roughlabel::sim;
  benchmark::Initialize(&argc, argv);
  TheScenario();  // built once, outside the timings
  benchmark::RunSpecifiedBenchmarks();
  Renderer renderer(TheScenario().world, Options().camera, RenderOptions());
  const double base = CpuSeconds(Baseline, 5);
  const double render = CpuSeconds([&] { return Render(renderer); }, 5);
  std::printf(
      "render 1024x544 (CPU time): %.1f ms = %.1fx the one-look-up-per-pixel baseline "
      "(%.1f ms)\n",
      render * 1e3, render / base, base * 1e3);
  return 0;
}
