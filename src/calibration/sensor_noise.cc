#include "roughlabel/calibration/sensor_noise.h"

#include <algorithm>
#include <cmath>

namespace roughlabel::calibration {
namespace {

double Median(std::vector<double> v) {
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  return v[mid];
}

}  // namespace

std::optional<WhiteNoiseEstimate> EstimateWhiteNoise(const std::vector<double>& t_s,
                                                     const std::vector<double>& values,
                                                     double min_abs_value, int min_samples) {
  const size_t n = std::min(t_s.size(), values.size());
  std::vector<double> d, dt;
  for (size_t i = 1; i + 1 < n; ++i) {
    // !(|v| > min) also skips NaN values.
    if (!(std::abs(values[i - 1]) > min_abs_value) || !(std::abs(values[i]) > min_abs_value) ||
        !(std::abs(values[i + 1]) > min_abs_value) || !std::isfinite(t_s[i - 1]) ||
        !std::isfinite(t_s[i])) {
      continue;
    }
    d.push_back(values[i - 1] - 2.0 * values[i] + values[i + 1]);
    dt.push_back(t_s[i] - t_s[i - 1]);
  }
  if (static_cast<int>(d.size()) < std::max(min_samples, 1)) return std::nullopt;
  const double median = Median(d);
  for (double& x : d) x = std::abs(x - median);
  WhiteNoiseEstimate e;
  e.sigma = 1.4826 * Median(d) / std::sqrt(6.0);
  e.sample_period_s = Median(dt);
  e.density = e.sigma * std::sqrt(std::max(e.sample_period_s, 0.0));
  e.samples = static_cast<int>(d.size());
  return e;
}

double IntegratedNoiseSigma(double density, double slow_rate_sigma, double dt_s, double floor) {
  const double white = std::isfinite(density) ? density * std::sqrt(std::max(dt_s, 0.0)) : 0.0;
  return std::max(floor, std::hypot(white, slow_rate_sigma * dt_s));
}

std::optional<WhiteNoiseEstimate> EstimateSpeedNoise(const std::vector<SpeedSample>& speed) {
  std::vector<double> t, v;
  t.reserve(speed.size());
  v.reserve(speed.size());
  for (const SpeedSample& s : speed) {
    t.push_back(s.t_s);
    v.push_back(s.speed_mps);
  }
  return EstimateWhiteNoise(t, v, 0.0);
}

std::optional<WhiteNoiseEstimate> EstimateGyroNoise(const std::vector<ImuSample>& imu) {
  std::vector<double> t;
  t.reserve(imu.size());
  for (const ImuSample& s : imu) t.push_back(s.t_s);
  std::optional<WhiteNoiseEstimate> out;
  double sum_sq = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> w;
    w.reserve(imu.size());
    for (const ImuSample& s : imu) w.push_back(s.gyro_radps[axis]);
    const auto e = EstimateWhiteNoise(t, w, 0.0);
    if (!e) return std::nullopt;
    sum_sq += e->sigma * e->sigma;
    out = *e;
  }
  out->sigma = std::sqrt(sum_sq / 3.0);
  out->density = out->sigma * std::sqrt(std::max(out->sample_period_s, 0.0));
  return out;
}

}  // namespace roughlabel::calibration
