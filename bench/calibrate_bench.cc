// The calibration solve on a synthetic 60 s session (600 keyframes at 10 Hz, 1500 landmarks,
// 0.5 px noise) against a baseline measured in the same process: the same problem with 30 s
// (half the keyframes), so the ratio shows how the solve scales with session length. A second
// pair measures the covariance step against the solve alone, a third the body-tilt model
// against the planar model on the same 60 s problem, a fourth the defaults (accelerometer
// factor, re-anchored second pass) against one pass without the accelerometer.
// Run: build/bench/calibrate_bench  (prints the ratios at the end)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>

#include "roughlabel/calibration/calibrator.h"
#include "roughlabel/calibration/synthetic.h"

namespace {

using namespace roughlabel::calibration;

std::map<std::string, double>& Times() {
  static std::map<std::string, double> t;
  return t;
}

const SyntheticSession& Session(double duration_s) {
  static std::map<double, SyntheticSession> sessions;
  auto it = sessions.find(duration_s);
  if (it == sessions.end()) {
    SyntheticOptions o;
    o.duration_s = duration_s;
    o.num_landmarks = static_cast<int>(25 * duration_s);
    o.pixel_noise_px = 0.5;
    o.depth_noise_per_m2 = 0.001;
    it = sessions.emplace(duration_s, MakeSyntheticSession(o)).first;
  }
  return it->second;
}

void Run(benchmark::State& state, double duration_s, bool covariance, const std::string& name,
         bool body_tilt = true, bool accelerometer = true) {
  const SyntheticSession& s = Session(duration_s);
  CalibrationOptions o;
  o.compute_covariance = covariance;
  o.estimate_body_tilt = body_tilt;
  o.accelerometer_factor = accelerometer && body_tilt;
  if (!accelerometer) o.reanchor_threshold_s = 0.0;
  o.ceres.num_threads = 2;
  double total = 0;
  int n = 0;
  for (auto _ : state) {
    auto r = Calibrate(s.problem, o);
    benchmark::DoNotOptimize(r);
    total += r.ok() ? r->solve_time_s + r->covariance_time_s : 0;
    ++n;
  }
  Times()[name] = total / std::max(1, n);
}

void BM_Solve60s(benchmark::State& s) { Run(s, 60.0, false, "solve60"); }
void BM_Solve30sBaseline(benchmark::State& s) { Run(s, 30.0, false, "solve30"); }
void BM_SolveAndCovariance60s(benchmark::State& s) { Run(s, 60.0, true, "cov60"); }
void BM_Solve60sPlanarBaseline(benchmark::State& s) { Run(s, 60.0, false, "planar60", false); }
void BM_Solve60sNoAccelerometerBaseline(benchmark::State& s) {
  Run(s, 60.0, false, "noaccel60", true, false);
}

BENCHMARK(BM_Solve30sBaseline)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Solve60s)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_SolveAndCovariance60s)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Solve60sPlanarBaseline)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Solve60sNoAccelerometerBaseline)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  auto& t = Times();
  if (t.count("solve30") && t.count("solve60") && t["solve30"] > 0 && t["solve60"] > 0) {
    std::printf("60 s solve %.2f s = %.2fx the 30 s baseline (%.2f s)\n", t["solve60"],
                t["solve60"] / t["solve30"], t["solve30"]);
  }
  if (t.count("cov60") && t.count("solve60") && t["solve60"] > 0) {
    std::printf("solve + covariance %.2f s = %.2fx the solve alone\n", t["cov60"],
                t["cov60"] / t["solve60"]);
  }
  if (t.count("planar60") && t.count("solve60") && t["planar60"] > 0) {
    std::printf("body-tilt model %.2f s = %.2fx the planar model (%.2f s)\n", t["solve60"],
                t["solve60"] / t["planar60"], t["planar60"]);
  }
  if (t.count("noaccel60") && t.count("solve60") && t["noaccel60"] > 0) {
    std::printf(
        "defaults (accelerometer, re-anchored) %.2f s = %.2fx one pass without the "
        "accelerometer (%.2f s)\n",
        t["solve60"], t["solve60"] / t["noaccel60"], t["noaccel60"]);
  }
  return 0;
}
