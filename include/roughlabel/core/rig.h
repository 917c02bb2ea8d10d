// The rig: topics, camera intrinsics, extrinsics, and priors of a data-collection session
// (SPEC §2). Plain data: reading and writing YAML lives in io/rig_io.h.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "roughlabel/core/camera.h"

namespace roughlabel {

struct RigTopics {
  std::string imu = "/imu/data";
  std::string odom = "/odom";
  std::string image = "/camera/left/image_rect_color";
  std::string depth = "/camera/depth";
  std::string camera_info = "/camera/left/camera_info";
  // Stereo (issue 18): the right camera of a horizontal pair and its CameraInfo (P[3] =
  // -fx * baseline_m, ROS convention). "" = none. With a right image and no `depth` topic,
  // `label` computes depth from the pair at read (geometry/stereo_depth.h).
  std::string right_image;
  std::string right_camera_info;
};

// Standard deviations of the rig's prior, used by calibration.
struct RigSigmas {
  double rotation_rad = 0.03;
  double translation_m = 0.05;
  double time_offset_s = 0.05;
};

struct Rig {
  RigTopics topics;
  // Used when the bag has no CameraInfo; a Kalibr file without `resolution` keeps 1024 x 544.
  PinholeCamera camera{1024, 544};
  // The lens of `camera`, used with it when the bag has no CameraInfo (a CameraInfo's model
  // and D win, as its K / P do): Kalibr's cam0.distortion_model / distortion_coeffs, or our
  // camera.distortion_model / distortion_coeffs. Names as geometry::ParseDistortionModel takes
  // them (radtan = plumb_bob, equidistant); empty or all-zero coefficients: no distortion.
  std::string distortion_model;
  std::vector<double> distortion_coeffs;
  // x_imu = imu_from_robot * x_robot; x_cam = cam_from_robot * x_robot (SPEC §1).
  Eigen::Isometry3d imu_from_robot = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d cam_from_robot = Eigen::Isometry3d::Identity();
  double path_height_m = 2.0;  // height of the robot-frame origin above the ground
  double gravity_mps2 = 9.81;
  double time_offset_s = 0.0;  // t_imu = t_cam + time_offset_s
  // Distance between the wheel tracks (m), for `label --footprint metric`; 0 = not given
  // (optional key `vehicle_width_m`).
  double vehicle_width_m = 0.0;
  RigSigmas sigmas;
};

// The rotation that takes the camera's optical axes (x right, y down, z forward) to the
// robot's (x forward, y left, z up): robot_from_cam for a camera looking straight ahead.
inline Eigen::Matrix3d RobotFromOpticalRotation() {
  Eigen::Matrix3d R;
  R << 0, 0, 1,  //
      -1, 0, 0,  //
      0, -1, 0;
  return R;
}

}  // namespace roughlabel
