#pragma once
// White-noise level of a sampled signal, estimated from the signal itself, so that the
// dead-reckoning factors are weighted by the noise the bag actually has instead of a guess.

#include <optional>
#include <vector>

#include "roughlabel/core/sensor_data.h"

namespace roughlabel::calibration {

struct WhiteNoiseEstimate {
  double sigma = 0.0;            // per sample, in the signal's unit
  double sample_period_s = 0.0;  // median spacing of the samples used
  // sigma * sqrt(sample_period_s): the noise of the signal's integral over an interval T
  // is density * sqrt(T) (unit * s^0.5).
  double density = 0.0;
  int samples = 0;  // second differences used
};

// sigma from the second differences d_i = v_{i-1} - 2 v_i + v_{i+1}: for white noise
// var(d) = 6 sigma², while a smooth signal contributes only its second derivative * dt²
// (e.g. 1 m/s³ of jerk at 50 Hz: 4e-4 m/s). Robust: sigma = 1.4826 MAD(d) / sqrt(6). Only
// triples whose three values all satisfy |v| > min_abs_value are used (wheel encoders of a
// standing vehicle read exactly zero; NaN values and times are skipped). nullopt with fewer
// than min_samples triples. It assumes the noise is white: odometry that is filtered before
// it is published has a smaller sample-to-sample noise than its integral's error.
std::optional<WhiteNoiseEstimate> EstimateWhiteNoise(const std::vector<double>& t_s,
                                                     const std::vector<double>& values,
                                                     double min_abs_value = 0.0,
                                                     int min_samples = 50);

// Standard deviation of a rate's integral over dt seconds: white noise of the given density
// (unit * s^0.5; NaN or 0: none) and a slowly varying error of slow_rate_sigma (unit, constant
// over the interval), independent, so sigma = max(floor, hypot(density sqrt(dt),
// slow_rate_sigma dt)).
double IntegratedNoiseSigma(double density, double slow_rate_sigma, double dt_s, double floor);

// The gyro's white noise: the root mean square over the three axes of each axis's estimate
// (samples' rates in any fixed axes; a sample's rate is its stamp's, so the body's motion is
// a smooth signal). nullopt with too few samples.
std::optional<WhiteNoiseEstimate> EstimateGyroNoise(const std::vector<ImuSample>& imu);

// The odometry's forward-speed noise.
std::optional<WhiteNoiseEstimate> EstimateSpeedNoise(const std::vector<SpeedSample>& speed);

}  // namespace roughlabel::calibration
