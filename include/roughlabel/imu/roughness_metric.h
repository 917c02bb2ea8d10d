// IMU roughness metric (SPEC §3; thesis §3.1): vertical acceleration a(t) with gravity
// removed, one of four filters, and the coarse / fine / continuous categorisations.
// Pure functions over signals; windows are counted in samples.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"

namespace roughlabel::imu {

enum class ImuFilter {
  kSmaRaw,         // trailing mean of a over the last N samples (fig. 3.2), N = 100
  kSmaEnergy,      // trailing mean of a^2 over the last N samples (fig. 3.4), N = 50
  kMeanSmooth,     // centred mean of a^2 (fig. 3.7, the thesis's best), N = 50
  kGaussianSmooth  // centred Gaussian-weighted mean of a^2 (fig. 3.8), N = 50
};
enum class ImuClasses { kCoarse, kFine, kContinuous };

StatusOr<ImuFilter> ParseImuFilter(const std::string& name);    // sma_raw, sma_energy, ...
StatusOr<ImuClasses> ParseImuClasses(const std::string& name);  // coarse, fine, continuous
std::string ImuFilterName(ImuFilter filter);
std::string ImuClassesName(ImuClasses classes);

struct ImuMetricOptions {
  ImuFilter filter = ImuFilter::kMeanSmooth;
  // Window length in samples; 0 = the filter's default (100 for sma_raw, 50 otherwise).
  // Trailing filters use the last N samples including the current one. Centred filters use
  // N/2 samples before and N/2 after the current one (2*(N/2)+1 samples: symmetric, so
  // there is no delay; "25 before, 25 after" in §3.1.3).
  int window_samples = 0;
  // Standard deviation of the Gaussian weights, in samples; 0 = window / 5 (MATLAB
  // gausswin's default alpha = 2.5 over the window).
  double gaussian_sigma_samples = 0.0;

  // window_samples >= 0, gaussian_sigma_samples finite and >= 0.
  Status Check() const;
};

int EffectiveWindow(const ImuMetricOptions& options);
double EffectiveSigma(const ImuMetricOptions& options);

// a(t) = (R_robot_from_imu * acc_imu)_z - g for every sample (SPEC §3).
std::vector<double> VerticalAcceleration(const std::vector<ImuSample>& samples,
                                         const Eigen::Matrix3d& robot_from_imu_rotation,
                                         double gravity_mps2);
// Yaw rate in the robot frame, (R_robot_from_imu * gyro)_z (SPEC §4).
std::vector<double> RobotYawRate(const std::vector<ImuSample>& samples,
                                 const Eigen::Matrix3d& robot_from_imu_rotation);

// Element-wise square.
// The three means leave non-finite x_j out of every window ("that exist" below means finite
// too); a window without a finite value gives NaN. One NaN or inf sample never spreads
// beyond the windows that contain it.
std::vector<double> Square(const std::vector<double>& x);
// y_i = mean(x_j, j in [i-n+1, i] that exist); n >= 1.
std::vector<double> TrailingMean(const std::vector<double>& x, int n);
// y_i = mean(x_j, j in [i-half, i+half] that exist); half >= 0.
std::vector<double> CentredMean(const std::vector<double>& x, int half);
// y_i = sum_j w_j x_j / sum_j w_j over j in [i-half, i+half] that exist,
// w_j = exp(-(j-i)^2 / (2 sigma^2)); sigma > 0.
std::vector<double> CentredGaussianMean(const std::vector<double>& x, int half, double sigma);

// The metric m(t) from a(t) with the chosen filter. Error on a bad window or sigma.
StatusOr<std::vector<double>> RoughnessMetric(const std::vector<double>& a,
                                              const ImuMetricOptions& options);

// Table 3.1: round(m) clamped to [0, 35], then 0-8 -> 0, 9-17 -> 1, 18-26 -> 2, 27-35 -> 3.
int CoarseClass(double metric);
// round(m) clamped to [0, 35] (§3.1.2).
int FineClass(double metric);
// Number of classes (4 or 36; 0 for continuous). The no-information value equals it.
int NumClasses(ImuClasses classes);
// The label value of a metric: the class as a float, or the metric itself for continuous;
// NaN metric -> the no-information value (NaN for continuous).
float LabelValue(double metric, ImuClasses classes);
float NoInformationValue(ImuClasses classes);

}  // namespace roughlabel::imu
