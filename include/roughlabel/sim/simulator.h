// The whole simulated session in memory except the frames (SPEC §11): plan, world, vehicle,
// IMU, odometry, camera schedule, truth path and rigs. Frames are made one at a time by
// MakeFrame, so that a caller can write them as they are made (bounded memory).
#pragma once

#include <cstdint>
#include <vector>

#include "roughlabel/core/rig.h"
#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"
#include "roughlabel/sim/drive.h"
#include "roughlabel/sim/renderer.h"
#include "roughlabel/sim/sensors.h"
#include "roughlabel/sim/truth.h"
#include "roughlabel/sim/vehicle.h"
#include "roughlabel/sim/world.h"

namespace roughlabel::sim {

// cam_from_robot for a camera at `position_robot` with roll, pitch (down positive) and yaw
// (left positive) relative to looking straight ahead.
Eigen::Isometry3d CamFromRobotMount(const Eigen::Vector3d& position_robot, double roll_rad,
                                    double pitch_down_rad, double yaw_rad);

// Where the true camera sits on the robot: position in the robot frame and roll, pitch (down
// positive) and yaw (left positive) from looking straight ahead. The default is
// configs/rig_sim.yaml's: 0.3 m ahead of and 0.1 m below the robot origin, pitched 12° down.
struct CameraMount {
  double x_m = 0.3, y_m = 0.0, z_m = -0.1;
  double roll_deg = 0.0, pitch_down_deg = 12.0, yaw_deg = 0.0;
  Eigen::Isometry3d CamFromRobot() const;

  // Within 10 m of the robot origin, angles within +-180 deg.
  Status Check() const;
};

// Where the true IMU sits: position in the robot frame and its axes' ZYX Euler angles
// relative to the robot's.
struct ImuMount {
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  double roll_deg = 0.0, pitch_deg = 0.0, yaw_deg = 0.0;
  Eigen::Isometry3d ImuFromRobot() const;

  // Within 10 m of the robot origin, angles within +-180 deg.
  Status Check() const;
};

struct SimulatorOptions {
  uint64_t seed = 1;
  DriveOptions drive;
  WorldOptions world;
  VehicleOptions vehicle;
  ImuOptions imu;
  OdometryOptions odometry;
  CameraTimingOptions camera_timing;
  DepthNoiseOptions depth;
  RenderOptions render;
  PinholeCamera camera{1024, 544, 600.0, 600.0, 511.5, 271.5};
  CameraMount camera_mount;
  ImuMount imu_mount;
  // rig_nominal.yaml = the true rig with cam_from_robot perturbed by a rotation of this angle
  // about a random axis and a translation of this length in a random direction.
  double perturb_rotation_rad = 2.0 * M_PI / 180.0;
  double perturb_translation_m = 0.05;
  int label_rows = 300;         // rows of the truth class image (SPEC §6 --max_label_rows)
  double truth_radius_m = 0.2;  // SPEC §7 r

  // Finite values in range; the message names the field (core/options_check.h).
  Status Check() const;
};

struct Scenario {
  DrivePlan plan;
  World world;
  VehicleTrajectory vehicle;
  std::vector<ImuSample> imu;  // session-relative stamps (t = 0 at the start)
  std::vector<SpeedSample> odometry;
  std::vector<CameraFrameTime> frames;
  Path truth_path;  // at the IMU stamps
  Rig true_rig;
  Rig nominal_rig;
};

// Checks the options (SimulatorOptions::Check) and builds the scenario.
StatusOr<Scenario> BuildScenario(const SimulatorOptions& options);

// The largest simulation step max_step_s / k (k = 1..20) of which both sensor periods are whole
// multiples (400 Hz with a 1 ms step: 0.5 ms); max_step_s when none is (Check then says why).
double SimulationStepFor(double imu_rate_hz, double odom_rate_hz, double max_step_s = 0.001);

struct SimulatedFrame {
  cv::Mat rgb;          // CV_8UC3 RGB
  cv::Mat depth;        // CV_32FC1 stereo-like depth (noisy, NaN invalid)
  cv::Mat true_depth;   // CV_32FC1 noise-free
  cv::Mat truth_class;  // CV_8UC1 point-to-plane class of the noise-free surface
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
};

// Renders capture `frame`; its depth noise depends only on the seed and the capture number.
SimulatedFrame MakeFrame(const Scenario& scenario, const SimulatorOptions& options,
                         const Renderer& renderer, TerrainRoughness* roughness,
                         const CameraFrameTime& frame);

}  // namespace roughlabel::sim
