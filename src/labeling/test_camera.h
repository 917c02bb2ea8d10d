// Test fixture shared by the labeling tests: a camera at the robot origin looking straight
// ahead (500 px focal length, 1024 x 544): a ground point x m ahead and 2 m below is at row
// v = 272 + 500 * 2 / x, column 512.
#pragma once

#include <Eigen/Geometry>

#include "roughlabel/core/camera.h"
#include "roughlabel/core/rig.h"

namespace roughlabel::labeling::testing {

inline Eigen::Isometry3d ForwardCamera() {
  Eigen::Isometry3d cam_from_robot = Eigen::Isometry3d::Identity();
  cam_from_robot.linear() = RobotFromOpticalRotation().transpose();
  return cam_from_robot;
}

const PinholeCamera kCamera{1024, 544, 500, 500, 512, 272};

}  // namespace roughlabel::labeling::testing
