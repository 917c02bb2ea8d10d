#include "roughlabel/imu/roughness_metric.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "roughlabel/core/options_check.h"

namespace roughlabel::imu {

StatusOr<ImuFilter> ParseImuFilter(const std::string& name) {
  if (name == "sma_raw") return ImuFilter::kSmaRaw;
  if (name == "sma_energy") return ImuFilter::kSmaEnergy;
  if (name == "mean_smooth") return ImuFilter::kMeanSmooth;
  if (name == "gaussian_smooth") return ImuFilter::kGaussianSmooth;
  return Status::Error("unknown --imu_filter '" + name +
                       "': use sma_raw, sma_energy, mean_smooth or gaussian_smooth");
}

StatusOr<ImuClasses> ParseImuClasses(const std::string& name) {
  if (name == "coarse") return ImuClasses::kCoarse;
  if (name == "fine") return ImuClasses::kFine;
  if (name == "continuous") return ImuClasses::kContinuous;
  return Status::Error("unknown --imu_classes '" + name + "': use coarse, fine or continuous");
}

std::string ImuFilterName(ImuFilter filter) {
  switch (filter) {
    case ImuFilter::kSmaRaw:
      return "sma_raw";
    case ImuFilter::kSmaEnergy:
      return "sma_energy";
    case ImuFilter::kMeanSmooth:
      return "mean_smooth";
    case ImuFilter::kGaussianSmooth:
      return "gaussian_smooth";
  }
  return "?";
}

std::string ImuClassesName(ImuClasses classes) {
  switch (classes) {
    case ImuClasses::kCoarse:
      return "coarse";
    case ImuClasses::kFine:
      return "fine";
    case ImuClasses::kContinuous:
      return "continuous";
  }
  return "?";
}

int EffectiveWindow(const ImuMetricOptions& options) {
  if (options.window_samples > 0) return options.window_samples;
  return options.filter == ImuFilter::kSmaRaw ? 100 : 50;
}

double EffectiveSigma(const ImuMetricOptions& options) {
  if (options.gaussian_sigma_samples > 0.0) return options.gaussian_sigma_samples;
  return EffectiveWindow(options) / 5.0;
}

std::vector<double> VerticalAcceleration(const std::vector<ImuSample>& samples,
                                         const Eigen::Matrix3d& robot_from_imu_rotation,
                                         double gravity_mps2) {
  std::vector<double> a(samples.size());
  const Eigen::RowVector3d row_z = robot_from_imu_rotation.row(2);
  for (size_t i = 0; i < samples.size(); ++i) {
    a[i] = row_z.dot(samples[i].accel_mps2) - gravity_mps2;
  }
  return a;
}

std::vector<double> RobotYawRate(const std::vector<ImuSample>& samples,
                                 const Eigen::Matrix3d& robot_from_imu_rotation) {
  std::vector<double> w(samples.size());
  const Eigen::RowVector3d row_z = robot_from_imu_rotation.row(2);
  for (size_t i = 0; i < samples.size(); ++i) w[i] = row_z.dot(samples[i].gyro_radps);
  return w;
}

std::vector<double> Square(const std::vector<double>& x) {
  std::vector<double> y(x.size());
  for (size_t i = 0; i < x.size(); ++i) y[i] = x[i] * x[i];
  return y;
}

namespace {

// Mean of x over [i - before, i + after] clamped to the signal, for every i (O(n)). A
// non-finite value is left out of every window it falls in (the running sums never see it,
// so one bad sample cannot poison the rest of the signal); a window with no finite value
// gives NaN.
std::vector<double> WindowMean(const std::vector<double>& x, int before, int after) {
  const long n = static_cast<long>(x.size());
  std::vector<double> y(x.size());
  // Prefix sums in long double: no visible rounding drift over millions of samples.
  std::vector<long double> prefix(x.size() + 1, 0.0L);
  std::vector<long> count(x.size() + 1, 0);
  for (long i = 0; i < n; ++i) {
    const bool finite = std::isfinite(x[i]);
    prefix[i + 1] = prefix[i] + (finite ? x[i] : 0.0);
    count[i + 1] = count[i] + (finite ? 1 : 0);
  }
  for (long i = 0; i < n; ++i) {
    const long lo = std::max(0L, i - before);
    const long hi = std::min(n - 1, i + after);
    const long used = count[hi + 1] - count[lo];
    y[i] = used > 0 ? static_cast<double>((prefix[hi + 1] - prefix[lo]) / used)
                    : std::numeric_limits<double>::quiet_NaN();
  }
  return y;
}

}  // namespace

std::vector<double> TrailingMean(const std::vector<double>& x, int n) {
  CHECK_GE(n, 1);
  return WindowMean(x, n - 1, 0);
}

std::vector<double> CentredMean(const std::vector<double>& x, int half) {
  CHECK_GE(half, 0);
  return WindowMean(x, half, half);
}

std::vector<double> CentredGaussianMean(const std::vector<double>& x, int half, double sigma) {
  CHECK_GE(half, 0);
  CHECK_GT(sigma, 0.0);
  std::vector<double> w(2 * half + 1);
  for (int k = -half; k <= half; ++k) w[k + half] = std::exp(-0.5 * (k / sigma) * (k / sigma));
  const long n = static_cast<long>(x.size());
  std::vector<double> y(x.size());
  for (long i = 0; i < n; ++i) {
    const long lo = std::max(0L, i - half);
    const long hi = std::min(n - 1, i + half);
    double sum = 0.0, weight = 0.0;
    for (long j = lo; j <= hi; ++j) {
      if (!std::isfinite(x[j])) continue;  // left out, as in WindowMean
      const double wj = w[j - i + half];
      sum += wj * x[j];
      weight += wj;
    }
    y[i] = weight > 0.0 ? sum / weight : std::numeric_limits<double>::quiet_NaN();
  }
  return y;
}

StatusOr<std::vector<double>> RoughnessMetric(const std::vector<double>& a,
                                              const ImuMetricOptions& options) {
  ROUGHLABEL_RETURN_IF_ERROR(options.Check());
  const int window = EffectiveWindow(options);
  switch (options.filter) {
    case ImuFilter::kSmaRaw:
      return TrailingMean(a, window);
    case ImuFilter::kSmaEnergy:
      return TrailingMean(Square(a), window);
    case ImuFilter::kMeanSmooth:
      return CentredMean(Square(a), window / 2);
    case ImuFilter::kGaussianSmooth:
      return CentredGaussianMean(Square(a), window / 2, EffectiveSigma(options));
  }
  return Status::Error("unknown IMU filter");
}

int FineClass(double metric) {
  if (!(metric > 0.0)) return 0;  // negative (sma_raw) and zero
  if (metric >= 35.0) return 35;
  return static_cast<int>(std::lround(metric));
}

int CoarseClass(double metric) { return FineClass(metric) / 9; }

int NumClasses(ImuClasses classes) {
  switch (classes) {
    case ImuClasses::kCoarse:
      return 4;
    case ImuClasses::kFine:
      return 36;
    case ImuClasses::kContinuous:
      return 0;
  }
  return 0;
}

float NoInformationValue(ImuClasses classes) {
  if (classes == ImuClasses::kContinuous) return std::numeric_limits<float>::quiet_NaN();
  return static_cast<float>(NumClasses(classes));
}

float LabelValue(double metric, ImuClasses classes) {
  if (std::isnan(metric)) return NoInformationValue(classes);
  switch (classes) {
    case ImuClasses::kCoarse:
      return static_cast<float>(CoarseClass(metric));
    case ImuClasses::kFine:
      return static_cast<float>(FineClass(metric));
    case ImuClasses::kContinuous:
      return static_cast<float>(metric);
  }
  return NoInformationValue(classes);
}

Status ImuMetricOptions::Check() const {
  // Upper bounds: a million samples is over an hour at 200 Hz; beyond, the window's loops
  // and the Gaussian kernel's size would be driven by a typo.
  ROUGHLABEL_CHECK_FIELD(InRange(window_samples, 0, 1000000), "window_samples",
                         "in 1..1000000 samples (or 0 for the filter's default)", window_samples);
  ROUGHLABEL_CHECK_FIELD(InRange(gaussian_sigma_samples, 0.0, 1e6), "gaussian_sigma_samples",
                         "in (0, 1e6] samples (or 0 for window / 5)", gaussian_sigma_samples);
  return Status::Ok();
}

}  // namespace roughlabel::imu
