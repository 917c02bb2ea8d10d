#include "roughlabel/calibration/sensor_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace roughlabel::calibration {
namespace {

TEST(SensorNoiseTest, HandWorkedSecondDifferences) {
  // Second differences 0, 1, -2, 1, 0: median 0, MAD 1 -> sigma = 1.4826 / sqrt(6).
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  const std::vector<double> v = {1, 1, 1, 2, 1, 1, 1};
  const auto e = EstimateWhiteNoise(t, v, 0.0, 5);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->samples, 5);
  EXPECT_NEAR(e->sigma, 1.4826 / std::sqrt(6.0), 1e-12);
  EXPECT_NEAR(e->sample_period_s, 0.1, 1e-12);
  EXPECT_NEAR(e->density, e->sigma * std::sqrt(0.1), 1e-12);
  EXPECT_FALSE(EstimateWhiteNoise(t, v, 0.0, 6).has_value());
  // A NaN sample removes the three triples it is part of, and nothing else.
  std::vector<double> with_nan = v;
  with_nan[1] = std::nan("");
  const auto n = EstimateWhiteNoise(t, with_nan, 0.0, 1);
  ASSERT_TRUE(n.has_value());
  EXPECT_EQ(n->samples, 3);
}

TEST(SensorNoiseTest, RecoversTheNoiseOfASmoothlyAcceleratingSpeed) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<SpeedSample> speed;
  for (int i = 0; i < 3000; ++i) {  // 60 s at 50 Hz
    const double t = i / 50.0;
    SpeedSample s;
    s.t_s = t;
    s.speed_mps = 3.0 + 2.0 * std::sin(0.7 * t) + noise(rng);
    speed.push_back(s);
  }
  // Standing still for 2 s: exact zeros are not noise and are left out.
  for (int i = 0; i < 100; ++i) speed.push_back({60.0 + i / 50.0, 0.0, 0.0});
  const auto e = EstimateSpeedNoise(speed);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->samples, 2998);
  // MAD's relative standard error is about 1.2 / sqrt(n) = 2 % for independent values; the
  // second differences of neighbours are correlated (rho = -2/3), about 3 %: 10 % is 3 sigma.
  EXPECT_NEAR(e->sigma, 0.05, 0.05 * 0.10);
  EXPECT_NEAR(e->sample_period_s, 0.02, 1e-9);

  // The smooth part alone is not mistaken for noise: 2 * 0.49 * 0.02² = 4e-4 m/s at most.
  for (auto& s : speed) s.speed_mps = s.t_s < 60.0 ? 3.0 + 2.0 * std::sin(0.7 * s.t_s) : 0.0;
  const auto smooth = EstimateSpeedNoise(speed);
  ASSERT_TRUE(smooth.has_value());
  EXPECT_LT(smooth->sigma, 4e-4);
}

TEST(SensorNoiseTest, RecoversTheGyroNoiseUnderBodyOscillations) {
  // 60 s at 200 Hz: the simulator's 1.5° roll and pitch oscillations at 0.7 and 1.1 Hz and a
  // turning yaw rate, plus white noise of 0.002 rad/s (x, y) and 0.004 rad/s (z).
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<ImuSample> imu;
  for (int i = 0; i < 12000; ++i) {
    const double t = i * 0.005;
    ImuSample s;
    s.t_s = t;
    s.gyro_radps = Eigen::Vector3d(0.026 * 4.4 * std::cos(4.4 * t) + 0.002 * n(rng),
                                   0.026 * 6.9 * std::cos(6.9 * t) + 0.002 * n(rng),
                                   0.3 * std::sin(0.2 * t) + 0.004 * n(rng));
    imu.push_back(s);
  }
  const auto e = EstimateGyroNoise(imu);
  ASSERT_TRUE(e.has_value());
  const double truth = std::sqrt((0.002 * 0.002 * 2 + 0.004 * 0.004) / 3.0);  // 0.002828
  EXPECT_NEAR(e->sigma, truth, 0.03 * truth);
  EXPECT_NEAR(e->sample_period_s, 0.005, 1e-12);
  EXPECT_NEAR(e->density, e->sigma * std::sqrt(0.005), 1e-15);
  imu.resize(20);
  EXPECT_FALSE(EstimateGyroNoise(imu).has_value());
}

TEST(SensorNoiseTest, IntegratedNoiseSigmaAddsWhiteAndSlowErrorsInQuadrature) {
  // 0.05 m/s per sample at 50 Hz: density 0.05 sqrt(0.02) m/s^0.5; over 0.2 s that is
  // 0.05 sqrt(0.02 * 0.2) = 0.0031623 m; slow 0.01 m/s * 0.2 s = 0.002 m; hypot = 0.0037417.
  const double density = 0.05 * std::sqrt(0.02);
  EXPECT_NEAR(IntegratedNoiseSigma(density, 0.01, 0.2, 0.002), 0.0037417, 1e-7);
  EXPECT_NEAR(IntegratedNoiseSigma(density, 0.0, 0.2, 0.0), 0.0031623, 1e-7);
  EXPECT_NEAR(IntegratedNoiseSigma(std::nan(""), 0.01, 0.2, 0.0), 0.002, 1e-12);  // unknown
  EXPECT_EQ(IntegratedNoiseSigma(density, 0.01, 0.2, 0.01), 0.01);                // the floor
}

}  // namespace
}  // namespace roughlabel::calibration
