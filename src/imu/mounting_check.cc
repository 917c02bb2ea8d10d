#include "roughlabel/imu/mounting_check.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "roughlabel/core/options_check.h"

namespace roughlabel::imu {
namespace {

std::string Num(double x, int precision) {
  std::ostringstream s;
  s << std::setprecision(precision) << x;
  return s.str();
}

double Degrees(double rad) { return rad * 180.0 / M_PI; }

}  // namespace

GravityDirection MeasureGravityDirection(const std::vector<ImuSample>& imu,
                                         const Eigen::Matrix3d& robot_from_imu) {
  GravityDirection g;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const ImuSample& s : imu) {
    if (!s.accel_mps2.allFinite()) continue;
    sum += s.accel_mps2;
    ++g.samples;
  }
  if (g.samples == 0) return g;
  g.mean_specific_force_robot_mps2 = robot_from_imu * (sum / g.samples);
  const double norm = g.mean_specific_force_robot_mps2.norm();
  if (norm > 0.0 && std::isfinite(norm)) {
    const double c = std::clamp(g.mean_specific_force_robot_mps2.z() / norm, -1.0, 1.0);
    g.angle_from_up_deg = Degrees(std::acos(c));
  }
  return g;
}

std::string NearestAxisName(const Eigen::Vector3d& d) {
  Eigen::Index axis = 0;
  d.cwiseAbs().maxCoeff(&axis);
  return std::string(d[axis] < 0 ? "-" : "+") + "xyz"[axis];
}

Eigen::Vector3d ExpectedSpecificForceImu(const Eigen::Matrix3d& robot_from_imu) {
  return robot_from_imu.transpose() * Eigen::Vector3d::UnitZ();
}

std::string FixingRotation(const Eigen::Vector3d& direction_robot) {
  Eigen::Vector3d d = direction_robot.normalized();
  // Within 15 deg of a signed axis: the mounting mistake is a quarter or half turn (the rest
  // is the vehicle's tilt), so the rotation is the one for that axis.
  Eigen::Index axis_index = 0;
  d.cwiseAbs().maxCoeff(&axis_index);
  if (std::abs(d[axis_index]) >= std::cos(15.0 * M_PI / 180.0)) {
    const double sign = d[axis_index] < 0 ? -1.0 : 1.0;
    d = Eigen::Vector3d::Zero();
    d[axis_index] = sign;
  }
  Eigen::Vector3d axis = d.cross(Eigen::Vector3d::UnitZ());
  const double angle = std::atan2(axis.norm(), d.z());
  if (axis.norm() < 1e-9) axis = Eigen::Vector3d::UnitX();  // along -z: about x
  axis.normalize();
  // Name a robot axis when the rotation is about one (within ~1 deg).
  std::string about;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(std::abs(axis[i]) - 1.0) < 2e-4) {
      const bool negative = axis[i] < 0;
      return "a " + Num(Degrees(negative ? -angle : angle), 3) +
             " deg rotation about the robot's " + "xyz"[i] + " axis";
    }
  }
  return "a " + Num(Degrees(angle), 3) + " deg rotation about the robot-frame axis (" +
         Num(axis.x(), 3) + ", " + Num(axis.y(), 3) + ", " + Num(axis.z(), 3) + ")";
}

Status CheckImuMounting(const GravityDirection& g, const std::string& where,
                        const ImuMountingOptions& o) {
  if (!std::isfinite(g.angle_from_up_deg) || g.angle_from_up_deg <= o.max_angle_deg) {
    return Status::Ok();
  }
  const Eigen::Vector3d& f = g.mean_specific_force_robot_mps2;
  return Status::Error(
      where + ": the IMU's mean specific force in the robot frame is (" + Num(f.x(), 3) + ", " +
      Num(f.y(), 3) + ", " + Num(f.z(), 3) + ") m/s^2, along robot " + NearestAxisName(f) + " (" +
      Num(g.angle_from_up_deg, 3) + " deg from +z, more than " + Num(o.max_angle_deg, 3) +
      "): gravity should be on robot +z, so the rig's imu_from_robot is probably missing " +
      FixingRotation(f) +
      " (robot_from_imu should be that rotation times the rig's); every roughness value would "
      "be wrong");
}

Status ImuMountingOptions::Check() const {
  ROUGHLABEL_CHECK_FIELD(Positive(max_angle_deg) && max_angle_deg <= 180.0, "max_angle_deg",
                         "in (0, 180] deg", max_angle_deg);
  return Status::Ok();
}

}  // namespace roughlabel::imu
