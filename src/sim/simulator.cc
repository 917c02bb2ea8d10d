#include "roughlabel/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "roughlabel/core/options_check.h"

namespace roughlabel::sim {

Eigen::Isometry3d CamFromRobotMount(const Eigen::Vector3d& position_robot, double roll_rad,
                                    double pitch_down_rad, double yaw_rad) {
  // robot_from_cam = R(yaw about z) R(pitch about y, down positive) R(roll about x) * optical.
  const Eigen::Matrix3d mount = RotationFromEuler(yaw_rad, pitch_down_rad, roll_rad);
  Eigen::Isometry3d robot_from_cam = Eigen::Isometry3d::Identity();
  robot_from_cam.linear() = mount * RobotFromOpticalRotation();
  robot_from_cam.translation() = position_robot;
  return robot_from_cam.inverse();
}

namespace {
constexpr double kRadPerDeg = M_PI / 180.0;
}  // namespace

Eigen::Isometry3d CameraMount::CamFromRobot() const {
  return CamFromRobotMount(Eigen::Vector3d(x_m, y_m, z_m), roll_deg * kRadPerDeg,
                           pitch_down_deg * kRadPerDeg, yaw_deg * kRadPerDeg);
}

Eigen::Isometry3d ImuMount::ImuFromRobot() const {
  Eigen::Isometry3d robot_from_imu = Eigen::Isometry3d::Identity();
  robot_from_imu.linear() =
      RotationFromEuler(yaw_deg * kRadPerDeg, pitch_deg * kRadPerDeg, roll_deg * kRadPerDeg);
  robot_from_imu.translation() = Eigen::Vector3d(x_m, y_m, z_m);
  return robot_from_imu.inverse();
}

namespace {

Status CheckMount(double x_m, double y_m, double z_m, double roll_deg, double pitch_deg,
                  double yaw_deg, const char* pitch_name) {
  for (const auto& [name, value] :
       {std::pair<const char*, double>{"x_m", x_m}, {"y_m", y_m}, {"z_m", z_m}}) {
    ROUGHLABEL_CHECK_FIELD(InRange(value, -10.0, 10.0), name, "in [-10, 10] m", value);
  }
  for (const auto& [name, value] : {std::pair<const char*, double>{"roll_deg", roll_deg},
                                    {pitch_name, pitch_deg},
                                    {"yaw_deg", yaw_deg}}) {
    ROUGHLABEL_CHECK_FIELD(InRange(value, -180.0, 180.0), name, "in [-180, 180] deg", value);
  }
  return Status::Ok();
}

}  // namespace

Status CameraMount::Check() const {
  return CheckMount(x_m, y_m, z_m, roll_deg, pitch_down_deg, yaw_deg, "pitch_down_deg");
}

Status ImuMount::Check() const {
  return CheckMount(x_m, y_m, z_m, roll_deg, pitch_deg, yaw_deg, "pitch_deg");
}

double SimulationStepFor(double imu_rate_hz, double odom_rate_hz, double max_step_s) {
  for (int k = 1; k <= 20; ++k) {
    const double step = max_step_s / k;
    bool fits = true;
    for (double rate : {imu_rate_hz, odom_rate_hz}) {
      const double steps = 1.0 / (rate * step);
      fits = fits && rate > 0.0 && std::fabs(steps - std::round(steps)) <= 1e-6;
    }
    if (fits) return step;
  }
  return max_step_s;
}

Status SimulatorOptions::Check() const {
  ROUGHLABEL_RETURN_IF_ERROR(InField("drive", drive.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(InField("imu", imu.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(InField("odometry", odometry.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(InField("camera_timing", camera_timing.Check()));
  if (imu.rate_hz * drive.step_s > 1.0 || odometry.rate_hz * drive.step_s > 1.0) {
    return Status::Error("sensor rates must be at most the simulation rate (1 kHz)");
  }
  for (const auto& [name, rate] : {std::pair<const char*, double>{"imu.rate_hz", imu.rate_hz},
                                   {"odometry.rate_hz", odometry.rate_hz}}) {
    const double steps = 1.0 / (rate * drive.step_s);
    if (std::fabs(steps - std::round(steps)) > 1e-6) {
      char message[256];
      std::snprintf(message, sizeof(message),
                    "`%s` %g Hz: its period is not a whole number of simulation steps of %g s "
                    "(SimulationStepFor picks a step that fits)",
                    name, rate, drive.step_s);
      return Status::Error(message);
    }
  }
  ROUGHLABEL_RETURN_IF_ERROR(InField("depth", depth.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(InField("world", world.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(InField("vehicle", vehicle.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(InField("render", render.Check()));
  ROUGHLABEL_CHECK_FIELD(InRange(camera.width, 1, 8192), "camera.width", "in 1..8192 px",
                         camera.width);
  ROUGHLABEL_CHECK_FIELD(InRange(camera.height, 1, 8192), "camera.height", "in 1..8192 px",
                         camera.height);
  // Focal lengths up to 1e5 px (a 0.5 deg field of view on 8192 px); the principal point
  // within one image size of the image.
  const double w = camera.width, h = camera.height;
  ROUGHLABEL_RETURN_IF_ERROR(InField("camera", AllInRange({{"fx", camera.fx, 0, 1e5, "px", true},
                                                           {"fy", camera.fy, 0, 1e5, "px", true},
                                                           {"cx", camera.cx, -w, 2 * w, "px"},
                                                           {"cy", camera.cy, -h, 2 * h, "px"}})));
  ROUGHLABEL_RETURN_IF_ERROR(InField("camera_mount", camera_mount.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(InField("imu_mount", imu_mount.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(
      AllInRange({{"perturb_rotation_rad", perturb_rotation_rad, 0, M_PI, "rad"},
                  {"perturb_translation_m", perturb_translation_m, 0, 10, "m"},
                  {"truth_radius_m", truth_radius_m, 0, 10, "m", true}}));
  ROUGHLABEL_CHECK_FIELD(label_rows >= 0, "label_rows", ">= 0", label_rows);
  return Status::Ok();
}

namespace {

Eigen::Vector3d RandomUnitVector(Rng& rng) {
  Eigen::Vector3d v(rng.Normal(), rng.Normal(), rng.Normal());
  return v.norm() > 1e-12 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::UnitX();
}

}  // namespace

StatusOr<Scenario> BuildScenario(const SimulatorOptions& o) {
  ROUGHLABEL_RETURN_IF_ERROR(o.Check());
  Scenario sc;
  {
    Rng rng = Rng::Stream(o.seed, 1);
    sc.plan = PlanDrive(o.drive, rng);
  }
  WorldOptions world_options = o.world;
  world_options.threads = std::max(world_options.threads, o.render.threads);
  ROUGHLABEL_ASSIGN_OR_RETURN(sc.world, GenerateWorld(world_options, sc.plan, Mix64(o.seed + 2)));
  VehicleOptions vehicle = o.vehicle;
  vehicle.gravity_mps2 = o.imu.gravity_mps2;
  sc.vehicle = SimulateVehicle(sc.world, sc.plan, vehicle);
  {
    Rng rng = Rng::Stream(o.seed, 3);
    sc.imu = SimulateImu(sc.vehicle, o.imu_mount.ImuFromRobot(), o.imu, o.drive.duration_s, rng);
  }
  {
    Rng rng = Rng::Stream(o.seed, 4);
    sc.odometry = SimulateOdometry(sc.vehicle, o.odometry, o.drive.duration_s, rng);
  }
  {
    Rng rng = Rng::Stream(o.seed, 5);
    sc.frames = ScheduleCamera(o.camera_timing, o.drive.duration_s, rng);
  }
  sc.truth_path = TruthPath(sc.vehicle, sc.imu);

  Rig& rig = sc.true_rig;
  rig.camera = o.camera;
  rig.cam_from_robot = o.camera_mount.CamFromRobot();
  rig.imu_from_robot = o.imu_mount.ImuFromRobot();
  rig.path_height_m = o.vehicle.path_height_m;
  rig.gravity_mps2 = o.imu.gravity_mps2;
  rig.time_offset_s = o.camera_timing.time_offset_s;
  sc.nominal_rig = rig;
  sc.nominal_rig.time_offset_s = 0.0;
  {
    Rng rng = Rng::Stream(o.seed, 7);
    const Eigen::Vector3d axis = RandomUnitVector(rng);
    const Eigen::Vector3d shift = RandomUnitVector(rng) * o.perturb_translation_m;
    // Perturb the camera's pose in the robot frame: robot_from_cam' = robot_from_cam * delta.
    Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
    delta.linear() = Eigen::AngleAxisd(o.perturb_rotation_rad, axis).toRotationMatrix();
    Eigen::Isometry3d robot_from_cam = rig.cam_from_robot.inverse() * delta;
    robot_from_cam.translation() += shift;
    sc.nominal_rig.cam_from_robot = robot_from_cam.inverse();
  }
  return sc;
}

SimulatedFrame MakeFrame(const Scenario& sc, const SimulatorOptions& o, const Renderer& renderer,
                         TerrainRoughness* roughness, const CameraFrameTime& frame) {
  SimulatedFrame out;
  out.world_from_cam =
      sc.vehicle.WorldFromRobot(frame.capture_s) * sc.true_rig.cam_from_robot.inverse();
  RenderedFrame rendered = renderer.Render(out.world_from_cam);
  out.rgb = rendered.rgb;
  out.true_depth = rendered.depth;
  Rng rng = Rng::Stream(o.seed, 1000 + static_cast<uint64_t>(frame.sequence));
  out.depth = MakeStereoDepth(rendered.depth, o.camera.fx, o.depth, rng);
  out.truth_class =
      TruthClassImage(rendered.depth, o.camera, out.world_from_cam, o.label_rows, roughness);
  return out;
}

}  // namespace roughlabel::sim
