// The vehicle: a Yamaha AS-X1-sized body (2 m wheelbase, 1.4 m track) on four quarter-car
// suspensions (sprung body with heave, roll and pitch; per wheel a spring-damper strut, an
// unsprung mass and a tyre spring that can leave the ground). The planned planar motion is
// imposed; the vertical dynamics respond to the terrain under the wheels, so the body's
// vertical acceleration grows with roughness and with speed (thesis §3.1.4).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "roughlabel/core/status.h"
#include "roughlabel/sim/drive.h"
#include "roughlabel/sim/world.h"

namespace roughlabel::sim {

struct VehicleOptions {
  double wheelbase_m = 2.0;
  double track_m = 1.4;
  double path_height_m = 2.0;  // robot origin above flat ground at rest (SPEC §2)
  double sprung_mass_kg = 600.0;
  double unsprung_mass_kg = 30.0;  // per wheel
  double roll_inertia_kgm2 = 220.0;
  double pitch_inertia_kgm2 = 550.0;
  double spring_npm = 16000.0;  // per strut
  double damper_nspm = 1500.0;  // per strut
  double tire_npm = 180000.0;
  double tire_nspm = 300.0;
  double wheel_radius_m = 0.3;
  double contact_half_length_m = 0.12;  // the tyre envelops the ground over its patch
  double travel_m = 0.12;               // bump stops beyond +-travel
  double bump_stop_factor = 12.0;
  double cg_height_m = 0.45;  // above the roll/pitch axis (inertial torques)
  double gravity_mps2 = 9.81;
  double preroll_s = 2.0;  // settle at rest before t = 0

  // Masses, springs, dampers and lengths > 0.
  Status Check() const;
};

// The robot frame's 3D pose at every plan step (t = k * step_s): position of the origin and
// Z-Y-X Euler angles (yaw, pitch, roll) in the world frame (z up).
struct VehicleTrajectory {
  double step_s = 0.001;
  std::vector<double> x_m, y_m, z_m, yaw_rad, pitch_rad, roll_rad;
  std::vector<double> speed_mps, yaw_rate_radps;
  std::vector<float> wheel_ground_m;  // 4 per step: mean ground height under the wheels
  size_t size() const { return x_m.size(); }
  double duration_s() const { return size() > 0 ? (size() - 1) * step_s : 0.0; }
  Eigen::Isometry3d WorldFromRobotAtStep(size_t k) const;
  // Linear interpolation between steps (clamped to the trajectory).
  Eigen::Isometry3d WorldFromRobot(double t_s) const;
};

VehicleTrajectory SimulateVehicle(const World& world, const DrivePlan& plan,
                                  const VehicleOptions& options);

// Rotation from Z-Y-X Euler angles: Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d RotationFromEuler(double yaw, double pitch, double roll);

}  // namespace roughlabel::sim
