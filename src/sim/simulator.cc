#include "roughlabel/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <string>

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

Eigen::Isometry3d DefaultCamFromRobot() {
  return CamFromRobotMount(Eigen::Vector3d(0.3, 0.0, -0.1), 0.0, 12.0 * M_PI / 180.0, 0.0);
}

namespace {

Status Positive(double value, const char* flag) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    return Status::Error(std::string(flag) + " must be positive (got " + std::to_string(value) +
                         ")");
  }
  return Status::Ok();
}

Status Validate(const SimulatorOptions& o) {
  ROUGHLABEL_RETURN_IF_ERROR(Positive(o.drive.duration_s, "--duration_s"));
  if (o.drive.duration_s > 3600.0) {
    return Status::Error("--duration_s must be at most 3600 s (one hour); split longer drives");
  }
  if (o.drive.rest_s < 0.0) return Status::Error("--rest_s must be >= 0");
  ROUGHLABEL_RETURN_IF_ERROR(Positive(o.drive.min_speed_mps, "--min_speed_kmh"));
  if (o.drive.max_speed_mps < o.drive.min_speed_mps || o.drive.max_speed_mps > 30.0) {
    return Status::Error("--max_speed_kmh must lie between --min_speed_kmh and 108 km/h");
  }
  ROUGHLABEL_RETURN_IF_ERROR(Positive(o.imu.rate_hz, "--imu_rate_hz"));
  ROUGHLABEL_RETURN_IF_ERROR(Positive(o.odometry.rate_hz, "--odom_rate_hz"));
  ROUGHLABEL_RETURN_IF_ERROR(Positive(o.camera_timing.rate_hz, "--camera_rate_hz"));
  if (o.imu.rate_hz * o.drive.step_s > 1.0 || o.odometry.rate_hz * o.drive.step_s > 1.0) {
    return Status::Error("sensor rates must be at most the simulation rate (1 kHz)");
  }
  if (!o.camera.valid()) {
    return Status::Error("--camera_width, --camera_height, --camera_fx, --camera_fy must be > 0");
  }
  if (o.camera.width > 8192 || o.camera.height > 8192) {
    return Status::Error("camera resolution above 8192 px is not supported");
  }
  if (o.camera_timing.drop_probability < 0.0 || o.camera_timing.drop_probability >= 1.0) {
    return Status::Error("--drop_probability must lie in [0, 1)");
  }
  if (o.label_rows < 0) return Status::Error("--truth_label_rows must be >= 0");
  ROUGHLABEL_RETURN_IF_ERROR(Positive(o.truth_radius_m, "--truth_p2p_radius_m"));
  ROUGHLABEL_RETURN_IF_ERROR(Positive(o.world.cell_m, "--world_cell_m"));
  if (o.world.cell_m > 0.2) return Status::Error("--world_cell_m must be at most 0.2 m");
  return Status::Ok();
}

Eigen::Vector3d RandomUnitVector(Rng& rng) {
  Eigen::Vector3d v(rng.Normal(), rng.Normal(), rng.Normal());
  return v.norm() > 1e-12 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::UnitX();
}

}  // namespace

StatusOr<Scenario> BuildScenario(const SimulatorOptions& o) {
  ROUGHLABEL_RETURN_IF_ERROR(Validate(o));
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
    sc.imu = SimulateImu(sc.vehicle, o.imu_from_robot, o.imu, o.drive.duration_s, rng);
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
  rig.cam_from_robot = o.cam_from_robot;
  rig.imu_from_robot = o.imu_from_robot;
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
