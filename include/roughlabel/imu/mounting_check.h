// Wrong IMU mounting (issue 15): the rig's imu_from_robot must bring the IMU's mean specific
// force (gravity, with the vehicle's own accelerations averaging out over a session) onto the
// robot's +z axis. A rotated IMU with a rig that does not say so puts gravity on the robot's
// -z or y axis, and the metric a(t) = (R acc)_z - g (SPEC §3) comes out ~1000 times too
// large. Pure.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"

namespace roughlabel::imu {

struct ImuMountingOptions {
  // Largest angle between the mean specific force in the robot frame and the robot's +z
  // axis. Driving on a 30 deg slope for a whole session is not a roughness-labeling session.
  double max_angle_deg = 30.0;

  // In (0, 180] deg, finite.
  Status Check() const;
};

struct GravityDirection {
  int samples = 0;  // finite samples averaged
  Eigen::Vector3d mean_specific_force_robot_mps2 = Eigen::Vector3d::Zero();
  // Angle from the robot's +z axis; NaN without samples or with a zero mean.
  double angle_from_up_deg = std::numeric_limits<double>::quiet_NaN();
};

// Mean of robot_from_imu * accel over the finite samples.
GravityDirection MeasureGravityDirection(const std::vector<ImuSample>& imu,
                                         const Eigen::Matrix3d& robot_from_imu);

// The nearest signed axis of a direction, e.g. "+z", "-y".
std::string NearestAxisName(const Eigen::Vector3d& direction);
// Which direction (IMU axes) a level IMU at rest reads +g along under the rig: its robot +z.
Eigen::Vector3d ExpectedSpecificForceImu(const Eigen::Matrix3d& robot_from_imu);

// The rotation Q (robot frame) that takes `direction` onto +z, as "a 180 deg rotation about
// the robot's x axis" (the shortest rotation; about x when the direction is -z).
std::string FixingRotation(const Eigen::Vector3d& direction_robot);

// Refuses an angle from up above max_angle_deg, naming the axis the force lies on and the
// rotation that would fix imu_from_robot. No samples or a zero mean: nothing to check (Ok).
Status CheckImuMounting(const GravityDirection& measured, const std::string& where,
                        const ImuMountingOptions& options);

}  // namespace roughlabel::imu
