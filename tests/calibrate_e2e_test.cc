// `roughlabel calibrate` end to end on a short simulated session, starting from the
// simulator's perturbed rig_nominal.yaml: it must recover the time offset and the camera
// rotation, write every output, and refuse sessions it cannot calibrate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "roughlabel/io/files.h"
#include "roughlabel/io/rig_io.h"
#include "tests/test_util.h"

namespace roughlabel {
namespace {
using testing_util::RunRoughlabel;
using testing_util::RunShell;

// Half resolution, 20 s: small enough for CI, long enough for turns and speed changes. No p2p
// is scored here: the lattice p2p truth saves the depth truth's ~0.1 s a frame.
const char kSession[] =
    " --duration_s 20 --rest_s 0.5 --camera_width 512 --camera_height 272 --camera_fx 300"
    " --camera_fy 300 --truth_label_rows 150 --time_offset_s 0.035"
    " --truth_p2p_source heightmap";

double RotationDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.rotation() * b.rotation().transpose()).angle() * 180.0 / M_PI;
}

TEST(Calibrate, RecoversOffsetAndRotationOfASimulatedSession) {
  const std::string dir = testing_util::MakeTempDir("calibrate");
  const auto sim = RunRoughlabel("simulate --out " + dir + "/sim --seed 3" + kSession);
  ASSERT_EQ(sim.exit_code, 0) << sim.stderr_text;
  const auto cal = RunRoughlabel("calibrate --bag " + dir + "/sim/session.bag --rig " + dir +
                                 "/sim/rig_nominal.yaml --out " + dir + "/cal/C.yaml --threads 2");
  ASSERT_EQ(cal.exit_code, 0) << cal.stderr_text;
  const auto truth = io::LoadRig(dir + "/sim/truth/rig.yaml");
  const auto nominal = io::LoadRig(dir + "/sim/rig_nominal.yaml");
  const auto c = io::LoadRig(dir + "/cal/C.yaml");
  ASSERT_TRUE(truth.ok() && nominal.ok()) << truth.status().message();
  ASSERT_TRUE(c.ok()) << c.status().message();
  std::cout << cal.stdout_text;
  const auto report = io::ReadFile(dir + "/cal/calibration_report.json");
  ASSERT_TRUE(report.ok());
  const auto j = nlohmann::json::parse(*report);
  // Issue 7: the offset within a few ms and the rotation within a few tenths of a degree
  // (measured: -0.05 ms and 0.06 deg from 35 ms and 2 deg; docs/calibration.md).
  const double nominal_offset_error = std::abs(nominal->time_offset_s - truth->time_offset_s);
  const double offset_error = std::abs(c->time_offset_s - truth->time_offset_s);
  std::cout << "time offset error: coarse "
            << 1e3 * (j["coarse_time_offset_s"].get<double>() - truth->time_offset_s)
            << " ms, joint solve " << 1e3 * (c->time_offset_s - truth->time_offset_s)
            << " ms, nominal " << 1e3 * nominal_offset_error << " ms\n";
  EXPECT_LT(offset_error, 0.003);
  const double before = RotationDeg(nominal->cam_from_robot, truth->cam_from_robot);
  const double after = RotationDeg(c->cam_from_robot, truth->cam_from_robot);
  std::cout << "rotation error: nominal " << before << " deg, calibrated " << after << " deg\n";
  EXPECT_LT(after, 0.4);
  // scripts/rig_errors.py (the experiment script's measure) agrees with this test's.
  const auto script =
      RunShell(std::string("/usr/bin/python3 ") + ROUGHLABEL_SOURCE_DIR +
               "/scripts/rig_errors.py " + dir + "/sim/truth/rig.yaml " + dir + "/cal/C.yaml");
  ASSERT_EQ(script.exit_code, 0) << script.stderr_text;
  double script_deg = -1.0;
  double roll = 0, pitch = 0, yaw = 0, dx = 0, dy = 0, dz = 0;
  ASSERT_EQ(std::sscanf(script.stdout_text.c_str(),
                        "rotation %lf deg (roll %lf pitch %lf yaw %lf); camera x/y/z %lf %lf %lf",
                        &script_deg, &roll, &pitch, &yaw, &dx, &dy, &dz),
            7)
      << script.stdout_text;
  EXPECT_NEAR(script_deg, after, 1e-3) << script.stdout_text;
  const Eigen::Vector3d dp = 100.0 * (c->cam_from_robot.inverse().translation() -
                                      truth->cam_from_robot.inverse().translation());
  EXPECT_NEAR(dx, dp.x(), 0.01);
  EXPECT_NEAR(dy, dp.y(), 0.01);
  EXPECT_NEAR(dz, dp.z(), 0.01);
  // Each solve's time split (issue 19): re-anchored, so two passes of a solve and a re-solve
  // without outliers (or none removed), whose iterations add up to the total.
  ASSERT_TRUE(j["solves"].is_array());
  ASSERT_GE(j["solves"].size(), 2u);
  int solve_iterations = 0;
  for (const auto& solve : j["solves"]) {
    solve_iterations += solve["iterations"].get<int>();
    EXPECT_GE(solve["total_time_s"].get<double>(), solve["jacobian_time_s"].get<double>());
  }
  EXPECT_EQ(solve_iterations, j["iterations"].get<int>());
  EXPECT_EQ(j["solves"].back()["stage"].get<std::string>().rfind("re-anchored", 0), 0u);
  // The other outputs: trajectory at IMU rate on the IMU clock, report text and JSON.
  const auto traj = io::ReadTrajectoryCsv(dir + "/cal/trajectory.csv");
  ASSERT_TRUE(traj.ok()) << traj.status().message();
  EXPECT_GT(traj->size(), 3000u);  // 200 Hz x ~20 s
  EXPECT_GT(j["reprojection_rms_px"]["before"].get<double>(),
            j["reprojection_rms_px"]["after"].get<double>());
  EXPECT_GT(j["landmarks"].get<int>(), 100);
  // The odometry noise the dead-reckoning factors are weighted with, measured from the bag
  // (the simulator's default: 0.05 m/s per sample at 50 Hz).
  EXPECT_NEAR(j["odometry_speed_noise"]["sigma_mps"].get<double>(), 0.05, 0.01);
  // ... and the gyro's (0.002 rad/s per sample; the bumps read a little high).
  EXPECT_NEAR(j["gyro_noise"]["sigma_radps"].get<double>(), 0.002, 0.001);
  EXPECT_TRUE(j["gyro_noise"]["used"].get<bool>());
  // The accelerometer factor is on by default; the coarse offset is ~20 ms off here, so the
  // keyframe variables were re-anchored at the solved offset and solved again.
  EXPECT_TRUE(j["accelerometer_factor"].get<bool>());
  ASSERT_EQ(j["accel_bias_mps2"].size(), 3u);
  EXPECT_TRUE(j["reanchored"].get<bool>());
  EXPECT_NEAR(j["first_pass_time_offset_s"].get<double>(), 0.035, 0.003);
  // Every failed affine alignment has one reason.
  const auto& a = j["affine_patches"];
  EXPECT_GT(a["refined"].get<int64_t>(), 0);
  EXPECT_EQ(a["failed"].get<int64_t>(),
            a["outside"].get<int64_t>() + a["not_converged"].get<int64_t>() +
                a["low_ncc"].get<int64_t>() + a["far_from_klt"].get<int64_t>() +
                a["no_template"].get<int64_t>());
  const auto keyframes = io::ReadFile(dir + "/cal/calibration_report_keyframes.csv");
  ASSERT_TRUE(keyframes.ok()) << keyframes.status().message();
  EXPECT_EQ(keyframes->rfind("t_s,x_m,y_m,theta_rad,z_m,roll_rad,pitch_rad\n", 0), 0u);
  EXPECT_EQ(std::count(keyframes->begin(), keyframes->end(), '\n'), j["keyframes"].get<int>() + 1);
  {  // The first keyframe is the height gauge (z = 0); times increase.
    std::istringstream rows(*keyframes);
    std::string line;
    std::getline(rows, line);
    double previous_t = -1.0;
    for (int row = 0; std::getline(rows, line); ++row) {
      double t = 0, x = 0, y = 0, theta = 0, z = 0;
      ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &t, &x, &y, &theta, &z), 5);
      if (row == 0) {
        EXPECT_NEAR(z, 0.0, 1e-3);
      }
      EXPECT_GT(t, previous_t);
      previous_t = t;
    }
  }
  const auto yaml = io::ReadFile(dir + "/cal/C.yaml");
  ASSERT_TRUE(yaml.ok());
  EXPECT_NE(yaml->find("std_devs:"), std::string::npos);
  EXPECT_NE(yaml->find("observability:"), std::string::npos);
  // The height: without the ground plane only body roll and pitch reveal it, so it is either
  // reported as prior-determined or close to the truth.
  const double z_error = c->cam_from_robot.inverse().translation().z() -
                         truth->cam_from_robot.inverse().translation().z();
  EXPECT_TRUE(yaml->find("camera_z_m: prior") != std::string::npos || std::abs(z_error) < 0.02)
      << "camera z error " << z_error << " m reported as data-determined";
  EXPECT_NE(yaml->find("verdict: \"usable\""), std::string::npos);
  EXPECT_EQ(j["verdict"], "usable");

  // Issue 15: a solve stopped before convergence exits 1 with the reason; the report says
  // why, and there is no C.yaml (or trajectory) that `label` could take.
  const auto stopped =
      RunRoughlabel("calibrate --bag " + dir + "/sim/session.bag --rig " + dir +
                    "/sim/rig_nominal.yaml --out " + dir + "/cal0/C.yaml --calib_max_iterations 0");
  EXPECT_EQ(stopped.exit_code, 1);
  EXPECT_NE(stopped.stderr_text.find("did not converge (NO_CONVERGENCE"), std::string::npos)
      << stopped.stderr_text;
  EXPECT_FALSE(io::FileExists(dir + "/cal0/C.yaml"));
  EXPECT_FALSE(io::FileExists(dir + "/cal0/trajectory.csv"));
  const auto failed_report = io::ReadFile(dir + "/cal0/calibration_report.txt");
  ASSERT_TRUE(failed_report.ok());
  EXPECT_NE(failed_report->find("verdict        failed: the solve did not converge"),
            std::string::npos);

  // A rig whose imu_from_robot turns the IMU upside down (Rx(180 deg)) is refused before any
  // work, with the rotation that fixes it.
  auto rig_text = io::ReadFile(dir + "/sim/rig_nominal.yaml");
  ASSERT_TRUE(rig_text.ok());
  const size_t at = rig_text->find("imu_from_robot:");
  ASSERT_NE(at, std::string::npos);
  const size_t end = rig_text->find(']', at) + 1;  // the 16 numbers span several lines
  rig_text->replace(at, end - at,
                    "imu_from_robot: [1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1]");
  ASSERT_TRUE(io::WriteFileAtomic(dir + "/rig_upside_down.yaml", *rig_text).ok());
  const auto upside_down =
      RunRoughlabel("calibrate --bag " + dir + "/sim/session.bag --rig " + dir +
                    "/rig_upside_down.yaml --out " + dir + "/cal1/C.yaml");
  EXPECT_EQ(upside_down.exit_code, 1);
  EXPECT_NE(upside_down.stderr_text.find("180 deg rotation about the robot's x axis"),
            std::string::npos)
      << upside_down.stderr_text;
  EXPECT_FALSE(io::FileExists(dir + "/cal1/C.yaml"));
}

TEST(Calibrate, RefusesATooShortSessionWithAReason) {
  const std::string dir = testing_util::MakeTempDir("calibrate_short");
  const auto sim =
      RunRoughlabel("simulate --out " + dir +
                    "/sim --seed 1 --duration_s 3 --rest_s 0.5 --camera_width 256"
                    " --camera_height 136 --camera_fx 150 --camera_fy 150 --truth_label_rows 75");
  ASSERT_EQ(sim.exit_code, 0) << sim.stderr_text;
  const auto cal = RunRoughlabel("calibrate --bag " + dir + "/sim/session.bag --rig " + dir +
                                 "/sim/rig_nominal.yaml --out " + dir + "/cal/C.yaml");
  EXPECT_EQ(cal.exit_code, 1);
  EXPECT_NE(cal.stderr_text.find("roughlabel calibrate:"), std::string::npos);
  EXPECT_NE(cal.stderr_text.find("at least"), std::string::npos) << cal.stderr_text;
  EXPECT_FALSE(io::FileExists(dir + "/cal/C.yaml"));
}

TEST(Calibrate, MissingInputsAreErrors) {
  const auto no_bag = RunRoughlabel("calibrate --rig x.yaml --out /tmp/x.yaml");
  EXPECT_EQ(no_bag.exit_code, 1);
  EXPECT_NE(no_bag.stderr_text.find("--bag"), std::string::npos);
  const auto bad = RunRoughlabel("calibrate --bag /nonexistent.bag --rig " +
                                 testing_util::TestDataPath("../../configs/rig_sim.yaml") +
                                 " --out /tmp/x.yaml");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.stderr_text.find("nonexistent.bag"), std::string::npos) << bad.stderr_text;
  // Settings that OpenCV or the whitening would reject are named before any work is done.
  for (const std::string flag :
       {"--calib_klt_window_px 1", "--calib_klt_max_iterations 0", "--calib_dr_min_sigma_m 0",
        "--calib_accel_noise_density 0", "--calib_accel_bias_sigma_mps2 0",
        "--calib_gravity_mps2 1", "--calib_reanchor_threshold_s -1",
        "--calib_linear_solver cholesky"}) {
    const auto setting = RunRoughlabel(
        "calibrate --bag /nonexistent.bag --rig x.yaml --out "
        "/tmp/x.yaml " +
        flag);
    EXPECT_EQ(setting.exit_code, 1) << flag;
    EXPECT_NE(setting.stderr_text.find(flag.substr(0, flag.find(' '))), std::string::npos)
        << flag << ": " << setting.stderr_text;
  }
  // The planar model without the accelerometer's attitude: the message says what to add.
  const auto planar = RunRoughlabel(
      "calibrate --bag /nonexistent.bag --rig x.yaml --out /tmp/x.yaml --calib_body_tilt=false");
  EXPECT_EQ(planar.exit_code, 1);
  EXPECT_NE(planar.stderr_text.find("--calib_accelerometer=false"), std::string::npos)
      << planar.stderr_text;
}

}  // namespace
}  // namespace roughlabel
