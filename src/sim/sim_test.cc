#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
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

// A small session for the rendering tests: quarter resolution, short drive.
SimulatorOptions SmallSession() {
  SimulatorOptions o;
  o.drive.duration_s = 4.0;
  o.drive.rest_s = 0.5;
  o.camera = PinholeCamera{256, 136, 150.0, 150.0, 127.5, 67.5};
  o.label_rows = 75;
  o.world.margin_m = 20.0;
  o.world.far_margin_m = 60.0;
  return o;
}

TEST(RendererTest, DepthAgreesWithTheHeightMapAndItsNoiseModel) {
  const SimulatorOptions o = SmallSession();
  auto sc = BuildScenario(o);
  ASSERT_TRUE(sc.ok()) << sc.status().message();
  Renderer renderer(sc->world, o.camera, o.render);
  TerrainRoughness roughness(sc->world, 0.2);
  const SimulatedFrame f = MakeFrame(*sc, o, renderer, &roughness, sc->frames[20]);
  int ground = 0, sky = 0, valid = 0;
  double worst = 0.0, sum_z2 = 0.0;
  for (int v = 0; v < f.true_depth.rows; ++v) {
    for (int u = 0; u < f.true_depth.cols; ++u) {
      const float z = f.true_depth.at<float>(v, u);
      if (!std::isfinite(z)) {
        ++sky;
        EXPECT_FALSE(std::isfinite(f.depth.at<float>(v, u)));  // sky is invalid
        continue;
      }
      ++ground;
      // The back-projected point lies on the height map.
      const Eigen::Vector3d p =
          f.world_from_cam * Eigen::Vector3d((u - o.camera.cx) * z / o.camera.fx,
                                             (v - o.camera.cy) * z / o.camera.fy, z);
      worst = std::max(worst, std::abs(p.z() - sc->world.Height(p.x(), p.y())));
      const float noisy = f.depth.at<float>(v, u);
      if (std::isfinite(noisy)) {
        ++valid;
        EXPECT_LE(z, o.depth.max_range_m);
        const double r = (noisy - z) / DepthSigma(z, o.camera.fx, o.depth);
        sum_z2 += r * r;
      }
    }
  }
  EXPECT_GT(sky, 1000);  // the top of the image is sky
  EXPECT_GT(ground, 15000);
  EXPECT_LT(worst, 2e-3);  // metres
  ASSERT_GT(valid, 10000);
  // Normalised residuals have unit variance: noise sigma = z^2 sigma_d / (f B).
  EXPECT_NEAR(std::sqrt(sum_z2 / valid), 1.0, 0.05);
  // The truth class image covers the label rows only.
  for (int v = 0; v < f.truth_class.rows - o.label_rows; ++v) {
    for (int u = 0; u < f.truth_class.cols; ++u) ASSERT_EQ(f.truth_class.at<uint8_t>(v, u), 4);
  }
  EXPECT_NE(f.truth_class.at<uint8_t>(f.truth_class.rows - 1, 128), 4);
}

TEST(RendererTest, SupersamplingAveragesThePixelAreaAndKeepsTheDepth) {
  const SimulatorOptions o = SmallSession();
  auto sc = BuildScenario(o);
  ASSERT_TRUE(sc.ok()) << sc.status().message();
  RenderOptions ro = o.render;
  const Renderer point(sc->world, o.camera, ro);
  ro.supersample = 3;
  const Renderer area(sc->world, o.camera, ro);
  const Eigen::Isometry3d world_from_cam =
      sc->vehicle.WorldFromRobot(sc->frames[20].capture_s) * sc->true_rig.cam_from_robot.inverse();
  const RenderedFrame a = point.Render(world_from_cam), b = area.Render(world_from_cam);
  // Same depth (the centre ray), same mean colour; less pixel-to-pixel grain noise.
  double mean_a = 0.0, mean_b = 0.0, grad_a = 0.0, grad_b = 0.0;
  int n = 0;
  for (int v = a.rgb.rows / 2; v < a.rgb.rows; ++v) {  // ground rows
    for (int u = 1; u < a.rgb.cols; ++u) {
      ASSERT_EQ(a.depth.at<float>(v, u), b.depth.at<float>(v, u));
      const double ga = a.rgb.at<cv::Vec3b>(v, u)[1], gb = b.rgb.at<cv::Vec3b>(v, u)[1];
      mean_a += ga;
      mean_b += gb;
      grad_a += std::abs(ga - a.rgb.at<cv::Vec3b>(v, u - 1)[1]);
      grad_b += std::abs(gb - b.rgb.at<cv::Vec3b>(v, u - 1)[1]);
      ++n;
    }
  }
  EXPECT_NEAR(mean_a / n, mean_b / n, 2.0);  // grey levels
  std::cout << "mean |horizontal difference|: point " << grad_a / n << ", 3x3 " << grad_b / n
            << " grey levels\n";
  EXPECT_LT(grad_b, 0.8 * grad_a);
}

TEST(RendererTest, ProjectedTruthPathLandsOnTheTrail) {
  SimulatorOptions o = SmallSession();
  o.world.hill_amplitude_m = 0.2;  // the labeler assumes flat ground (SPEC §5)
  auto sc = BuildScenario(o);
  ASSERT_TRUE(sc.ok()) << sc.status().message();
  Renderer renderer(sc->world, o.camera, o.render);
  TerrainRoughness roughness(sc->world, 0.2);
  int checked = 0, on_trail = 0;
  for (size_t i = 10; i < sc->frames.size(); i += 10) {
    const CameraFrameTime& frame = sc->frames[i];
    const SimulatedFrame f = MakeFrame(*sc, o, renderer, &roughness, frame);
    // Path points ahead, in the robot frame at the capture time, on the ground (SPEC §5).
    const size_t k0 = static_cast<size_t>(std::lround(frame.capture_s / sc->vehicle.step_s));
    const double x0 = sc->vehicle.x_m[k0], y0 = sc->vehicle.y_m[k0], th = sc->vehicle.yaw_rad[k0];
    for (size_t k = k0; k < sc->vehicle.size(); k += 100) {
      const double dx = sc->vehicle.x_m[k] - x0, dy = sc->vehicle.y_m[k] - y0;
      const Eigen::Vector3d p_robot(std::cos(th) * dx + std::sin(th) * dy,
                                    -std::sin(th) * dx + std::cos(th) * dy,
                                    -sc->true_rig.path_height_m);
      const Eigen::Vector3d p_cam = sc->true_rig.cam_from_robot * p_robot;
      if (p_cam.z() <= 0.0) continue;
      const double u = o.camera.fx * p_cam.x() / p_cam.z() + o.camera.cx;
      const double v = o.camera.fy * p_cam.y() / p_cam.z() + o.camera.cy;
      const int ui = static_cast<int>(std::lround(u)), vi = static_cast<int>(std::lround(v));
      if (ui < 0 || vi < 0 || ui >= o.camera.width || vi >= o.camera.height) continue;
      if (vi < o.camera.height - o.label_rows) break;
      const float z = f.true_depth.at<float>(vi, ui);
      ASSERT_TRUE(std::isfinite(z));
      const Eigen::Vector3d hit =
          f.world_from_cam * Eigen::Vector3d((ui - o.camera.cx) * z / o.camera.fx,
                                             (vi - o.camera.cy) * z / o.camera.fy, z);
      ++checked;
      if (sc->world.SurfaceAt(hit.x(), hit.y()) != Surface::kGrass) ++on_trail;
    }
  }
  ASSERT_GT(checked, 10);
  EXPECT_GE(on_trail, checked * 9 / 10) << on_trail << " of " << checked;
}

TEST(ScenarioTest, NominalRigIsPerturbedAndTimingFollowsTheOffset) {
  SimulatorOptions o = SmallSession();
  o.drive.duration_s = 2.0;
  o.camera_timing.drop_probability = 0.0;
  auto sc = BuildScenario(o);
  ASSERT_TRUE(sc.ok());
  const Eigen::Isometry3d delta =
      sc->true_rig.cam_from_robot * sc->nominal_rig.cam_from_robot.inverse();
  EXPECT_NEAR(Eigen::AngleAxisd(delta.linear()).angle(), 2.0 * M_PI / 180.0, 1e-9);
  const Eigen::Vector3d true_centre = sc->true_rig.cam_from_robot.inverse().translation();
  const Eigen::Vector3d nominal_centre = sc->nominal_rig.cam_from_robot.inverse().translation();
  EXPECT_NEAR((true_centre - nominal_centre).norm(), 0.05, 1e-9);
  EXPECT_EQ(sc->nominal_rig.time_offset_s, 0.0);
  EXPECT_EQ(sc->true_rig.time_offset_s, 0.03);
  for (const CameraFrameTime& f : sc->frames) {
    EXPECT_NEAR(f.stamp_s + o.camera_timing.time_offset_s, f.capture_s, 1e-12);
  }
  EXPECT_EQ(sc->frames.size(), 20u);  // 10 Hz from 0.05 s to 2 s
  // Truth path at the IMU stamps, from the origin.
  ASSERT_EQ(sc->truth_path.size(), sc->imu.size());
  EXPECT_EQ(sc->truth_path[0].x_m, 0.0);
  EXPECT_EQ(sc->truth_path[0].theta_rad, 0.0);
  // Bad options are errors naming the field.
  o.drive.duration_s = -1.0;
  auto bad = BuildScenario(o);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("`drive.duration_s`"), std::string::npos);
}

TEST(ScenarioTest, SameSeedSameScenarioDifferentSeedDifferentWorld) {
  SimulatorOptions o = SmallSession();
  o.drive.duration_s = 1.0;
  auto a = BuildScenario(o), b = BuildScenario(o);
  o.seed = 2;
  auto c = BuildScenario(o);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  ASSERT_EQ(a->imu.size(), b->imu.size());
  for (size_t i = 0; i < a->imu.size(); ++i) {
    ASSERT_EQ(a->imu[i].accel_mps2, b->imu[i].accel_mps2);
    ASSERT_EQ(a->imu[i].gyro_radps, b->imu[i].gyro_radps);
  }
  EXPECT_NE(a->world.Height(5.0, 3.0), c->world.Height(5.0, 3.0));
}

}  // namespace
}  // namespace roughlabel::sim

namespace roughlabel::sim {
namespace {

TEST(SimulatorOptionsTest, EveryPartIsCheckedAndNamedByItsFieldPath) {
  EXPECT_TRUE(SimulatorOptions().Check().ok());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto message = [](auto mutate) {
    SimulatorOptions o;
    mutate(o);
    return o.Check().message();
  };
  EXPECT_EQ(message([](SimulatorOptions& o) { o.drive.rest_s = -1; }),
            "`drive.rest_s` must be in [0, 600] s (got -1)");
  EXPECT_EQ(message([&](SimulatorOptions& o) { o.imu.gyro_noise_radps = nan; }),
            "`imu.gyro_noise_radps` must be in [0, 10] rad/s (got nan)");
  EXPECT_EQ(message([](SimulatorOptions& o) { o.odometry.scale_error = 0.9; }),
            "`odometry.scale_error` must be in [-0.5, 0.5] (got 0.9)");
  EXPECT_EQ(message([](SimulatorOptions& o) { o.camera_timing.drop_probability = 1; }),
            "`camera_timing.drop_probability` must be in [0, 1) (got 1)");
  EXPECT_EQ(message([](SimulatorOptions& o) { o.depth.baseline_m = 0; }),
            "`depth.baseline_m` must be in (0, 10] m (got 0)");
  EXPECT_EQ(message([](SimulatorOptions& o) { o.world.margin_m = 1e6; }),
            "`world.margin_m` must be in [1, 1000] m (got 1e+06)");
  EXPECT_EQ(message([](SimulatorOptions& o) { o.vehicle.spring_npm = -5; }),
            "`vehicle.spring_npm` must be > 0 (got -5)");
  EXPECT_EQ(message([](SimulatorOptions& o) { o.render.supersample = 9; }),
            "`render.supersample` must be in 1..8 (got 9)");
  EXPECT_EQ(message([&](SimulatorOptions& o) { o.camera_mount.pitch_down_deg = nan; }),
            "`camera_mount.pitch_down_deg` must be in [-180, 180] deg (got nan)");
  EXPECT_EQ(message([](SimulatorOptions& o) { o.imu_mount.z_m = 20; }),
            "`imu_mount.z_m` must be in [-10, 10] m (got 20)");
  EXPECT_EQ(message([](SimulatorOptions& o) { o.camera.fx = 0; }),
            "`camera.fx` must be in (0, 100000] px (got 0)");
}

// Huge values (1e300) crashed the renderer (hill or grain amplitudes), wrote negative stamps
// (jitter) or silently made nonsense (noise, focal lengths): each has an upper bound now.
TEST(SimulatorOptionsTest, HugeValuesAreRefused) {
  const auto message = [](auto mutate) {
    SimulatorOptions o;
    mutate(o);
    return o.Check().message();
  };
  EXPECT_EQ(message([](SimulatorOptions& o) { o.world.hill_amplitude_m = 1e300; }),
            "`world.hill_amplitude_m` must be in [0, 100] m (got 1e+300)");
  EXPECT_EQ(message([](SimulatorOptions& o) { o.world.rocks_amplitude_m = 11; }),
            "`world.rocks_amplitude_m` must be in [0, 10] m (got 11)");
  EXPECT_EQ(message([](SimulatorOptions& o) { o.camera_timing.jitter_s = 1e300; }),
            "`camera_timing.jitter_s` must be in [0, a quarter of the frame interval] s (got "
            "1e+300)");
  EXPECT_EQ(message([](SimulatorOptions& o) { o.imu.accel_noise_mps2 = 1e300; }),
            "`imu.accel_noise_mps2` must be in [0, 100] m/s^2 (got 1e+300)");
  EXPECT_EQ(message([](SimulatorOptions& o) { o.odometry.speed_noise_mps = 1e300; }),
            "`odometry.speed_noise_mps` must be in [0, 10] m/s (got 1e+300)");
  EXPECT_EQ(message([](SimulatorOptions& o) { o.drive.max_accel_mps2 = 1e300; }),
            "`drive.max_accel_mps2` must be in (0, 20] m/s^2 (got 1e+300)");
  EXPECT_EQ(message([](SimulatorOptions& o) { o.drive.min_speed_mps = 1e300; }),
            "`drive.min_speed_mps` must be in (0, 30] m/s (108 km/h) (got 1e+300)");
  EXPECT_EQ(message([](SimulatorOptions& o) { o.camera.cx = 1e300; }),
            "`camera.cx` must be in [-1024, 2048] px (got 1e+300)");
  EXPECT_EQ(message([](SimulatorOptions& o) { o.depth.max_range_m = 1e300; }),
            "`depth.max_range_m` must be in (0, 1000] m (got 1e+300)");
  EXPECT_EQ(message([](SimulatorOptions& o) { o.perturb_rotation_rad = 1e300; }),
            "`perturb_rotation_rad` must be in [0, 3.14159] rad (got 1e+300)");
  EXPECT_EQ(message([](SimulatorOptions& o) { o.truth_radius_m = 1e300; }),
            "`truth_radius_m` must be in (0, 10] m (got 1e+300)");
}

// The far field (hills for the distant view) is sized by the drive's bounding box: refused
// before allocating when it needs more cells than the limit.
TEST(SimulatorOptionsTest, FarFieldLargerThanTheCellLimitIsRefusedBeforeAllocating) {
  DriveOptions d;
  d.duration_s = 30;
  Rng rng = Rng::Stream(1, 1);
  const DrivePlan plan = PlanDrive(d, rng);
  WorldOptions w;
  w.margin_m = 2;
  w.max_cells = 100000;  // the fine grid of this short drive fits, its far field does not
  w.far_margin_m = 250;
  const auto world = GenerateWorld(w, plan, 3);
  ASSERT_FALSE(world.ok());
  EXPECT_NE(world.status().message().find("far field"), std::string::npos)
      << world.status().message();
}

}  // namespace
}  // namespace roughlabel::sim
