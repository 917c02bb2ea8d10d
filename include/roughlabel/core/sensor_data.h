// Plain sensor data shared by every module. SI units; stamps in seconds on the clock the
// message's header carries (SPEC §1-2).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace roughlabel {

// One sensor_msgs/Imu message, in the IMU's own axes.
struct ImuSample {
  double t_s = 0.0;
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();  // specific force, gravity included
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();
};

// Forward speed (and, where the message has it, yaw rate) from nav_msgs/Odometry or
// geometry_msgs/TwistStamped, in the robot frame.
struct SpeedSample {
  double t_s = 0.0;
  double speed_mps = 0.0;       // twist.linear.x
  double yaw_rate_radps = 0.0;  // twist.angular.z
};

// A planar robot pose in the dead-reckoning frame (origin = first sample), SPEC §4.
struct PathSample {
  double t_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
};
using Path = std::vector<PathSample>;

// Counts of stamp problems in one stream; reported, never silently dropped (SPEC §2).
struct StampStats {
  int count = 0;
  int out_of_order = 0;  // stamp smaller than the previous message's
  int duplicates = 0;    // stamp equal to the previous message's
  int zero_stamps = 0;   // header stamp zero: bag receive time used instead
};

}  // namespace roughlabel
