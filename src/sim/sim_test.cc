#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

#include "roughlabel/sim/drive.h"
#include "roughlabel/sim/random.h"
#include "roughlabel/sim/renderer.h"
#include "roughlabel/sim/sensors.h"
#include "roughlabel/sim/simulator.h"
#include "roughlabel/sim/truth.h"
#include "roughlabel/sim/vehicle.h"
#include "roughlabel/sim/world.h"

namespace roughlabel::sim {
namespace {

TEST(RngTest, SameSeedSameSequenceAndNormalMoments) {
  Rng a(42), b(42), c(43);
  EXPECT_EQ(a.Next(), b.Next());
  EXPECT_NE(a.Next(), c.Next());
  Rng rng(7);
  double sum = 0.0, sum2 = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.02);
  EXPECT_NEAR(sum2 / n, 1.0, 0.02);
  for (int i = 0; i < 1000; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(NoiseTest, ValueNoiseIsBoundedAndInterpolatesLattice) {
  EXPECT_DOUBLE_EQ(ValueNoise(3.0, -2.0, 5), LatticeValue(3, -2, 5));
  for (int i = 0; i < 1000; ++i) {
    const double v = ValueNoise(i * 0.37, i * -0.11, 9);
    ASSERT_LE(std::abs(v), 1.0);
  }
}

TEST(TruthTest, RoughnessClassesFollowTable32) {
  EXPECT_EQ(RoughnessClass(0.0), 0);
  EXPECT_EQ(RoughnessClass(0.0399), 0);
  EXPECT_EQ(RoughnessClass(0.04), 1);
  EXPECT_EQ(RoughnessClass(0.0699), 1);
  EXPECT_EQ(RoughnessClass(0.07), 2);
  EXPECT_EQ(RoughnessClass(0.09), 3);
  EXPECT_EQ(RoughnessClass(1.0), 3);
}

// A straight drive at constant speed over a fixed layout: trail, then each rough surface.
DriveOptions StraightDrive(double speed_mps, double duration_s) {
  DriveOptions d;
  d.duration_s = duration_s;
  d.lookahead_s = 1.0;
  d.rest_s = 0.0;
  d.min_speed_mps = d.max_speed_mps = speed_mps;
  d.max_accel_mps2 = 100.0;
  d.accel_lag_s = 0.001;
  d.straight_probability = 1.0;
  return d;
}

WorldOptions LayoutWorld() {
  WorldOptions w;
  w.margin_m = 8.0;
  w.far_margin_m = 40.0;
  w.hill_amplitude_m = 0.0;
  w.offtrail_patches_per_ha = 0.0;
  w.segments = {{20.0, 40.0, Surface::kGravel},
                {60.0, 80.0, Surface::kRuts},
                {100.0, 120.0, Surface::kRocks}};
  return w;
}

TEST(WorldTest, PatchRoughnessSpansTheFourClasses) {
  Rng rng(1);
  const DrivePlan plan = PlanDrive(StraightDrive(10.0, 13.0), rng);
  auto world = GenerateWorld(LayoutWorld(), plan, 3);
  ASSERT_TRUE(world.ok()) << world.status().message();
  TerrainRoughness roughness(*world, 0.2);
  // Median roughness on the trail centre strip of each stretch.
  auto median_at = [&](double x0, double x1) {
    std::vector<float> values;
    for (double x = x0; x < x1; x += 0.13) {
      for (double y = -1.0; y <= 1.0; y += 0.11) values.push_back(roughness.At(x, y));
    }
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    return values[values.size() / 2];
  };
  const double trail = median_at(3.0, 18.0), gravel = median_at(22.0, 38.0),
               ruts = median_at(62.0, 78.0), rocks = median_at(102.0, 118.0);
  std::printf("median p2p: trail %.4f gravel %.4f ruts %.4f rocks %.4f\n", trail, gravel, ruts,
              rocks);
  // The trail is class 0; the rough surfaces are several times rougher (their true
  // point-to-plane distances saturate near 3 cm at r = 0.2 m, see docs/simulator.md).
  EXPECT_EQ(RoughnessClass(trail), 0);
  EXPECT_LT(trail, 0.01);
  for (double rough : {gravel, ruts, rocks}) EXPECT_GT(rough, 3.0 * trail);
  EXPECT_EQ(world->SurfaceAt(30.0, 0.0), Surface::kGravel);
  EXPECT_EQ(world->SurfaceAt(10.0, 0.0), Surface::kTrail);
  EXPECT_EQ(world->SurfaceAt(10.0, 5.0), Surface::kGrass);
}

double MeanVerticalEnergy(const std::vector<ImuSample>& imu, double t0, double t1, double g) {
  double sum = 0.0;
  int n = 0;
  for (const ImuSample& s : imu) {
    if (s.t_s < t0 || s.t_s > t1) continue;
    const double a = s.accel_mps2.z() - g;
    sum += a * a;
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

TEST(VehicleTest, ImuAtRestMeasuresGravity) {
  SimulatorOptions o;
  o.drive.duration_s = 1.5;
  o.drive.rest_s = 1.0;
  o.world.margin_m = 10.0;
  o.world.far_margin_m = 30.0;
  auto sc = BuildScenario(o);
  ASSERT_TRUE(sc.ok()) << sc.status().message();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int n = 0;
  for (const ImuSample& s : sc->imu) {
    if (s.t_s > 0.9) break;
    mean += s.accel_mps2;
    ++n;
  }
  mean /= n;
  // |mean| = g within the bias (0.03 per axis, 1 sigma) and the averaged noise.
  EXPECT_NEAR(mean.norm(), 9.81, 0.15);
  EXPECT_EQ(sc->imu.size(), 301u);  // 200 Hz over [0, 1.5]
  EXPECT_EQ(sc->odometry.size(), 76u);
}

TEST(VehicleTest, VerticalEnergyGrowsWithRoughnessAndSpeed) {
  // Same world (laid along the fast drive), driven at 3 and 10 m/s.
  Rng rng(1);
  const DrivePlan fast = PlanDrive(StraightDrive(10.0, 13.0), rng);
  const DrivePlan slow = PlanDrive(StraightDrive(3.0, 40.0), rng);
  auto world = GenerateWorld(LayoutWorld(), fast, 3);
  ASSERT_TRUE(world.ok());
  ImuOptions imu_options;
  imu_options.accel_noise_mps2 = 0.0;
  imu_options.accel_bias_mps2 = 0.0;
  auto energy = [&](const DrivePlan& plan, double speed, double x0, double x1) {
    const VehicleTrajectory tr = SimulateVehicle(*world, plan, VehicleOptions());
    Rng imu_rng(2);
    const auto imu =
        SimulateImu(tr, Eigen::Isometry3d::Identity(), imu_options, tr.duration_s() - 0.1, imu_rng);
    return MeanVerticalEnergy(imu, x0 / speed, x1 / speed, 9.81);
  };
  const double trail_fast = energy(fast, 10.0, 5.0, 18.0);
  const double trail_slow = energy(slow, 3.0, 5.0, 18.0);
  const double ruts_fast = energy(fast, 10.0, 62.0, 78.0);
  const double ruts_slow = energy(slow, 3.0, 62.0, 78.0);
  const double rocks_fast = energy(fast, 10.0, 102.0, 118.0);
  const double rocks_slow = energy(slow, 3.0, 102.0, 118.0);
  std::printf(
      "mean a^2 (m/s^2)^2 at 3 / 10 m/s: trail %.3f / %.3f, ruts %.3f / %.3f, "
      "rocks %.3f / %.3f\n",
      trail_slow, trail_fast, ruts_slow, ruts_fast, rocks_slow, rocks_fast);
  // Rougher than the trail at both speeds, and rougher when faster (thesis §3.1.4).
  EXPECT_GT(ruts_fast, 10.0 * trail_fast);
  EXPECT_GT(rocks_fast, 10.0 * trail_fast);
  EXPECT_GT(rocks_slow, 10.0 * trail_slow);
  EXPECT_GT(trail_fast, 1.5 * trail_slow);
  EXPECT_GT(ruts_fast, 1.5 * ruts_slow);
  EXPECT_GT(rocks_fast, 1.5 * rocks_slow);
}

}  // namespace
}  // namespace roughlabel::sim
