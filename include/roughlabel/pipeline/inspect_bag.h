// `roughlabel inspect`: what is in a bag, and what is wrong with its stamps (SPEC §9).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "roughlabel/core/status.h"
#include "roughlabel/imu/mounting_check.h"
#include "roughlabel/io/bag_reader.h"

namespace roughlabel::pipeline {

StatusOr<io::BagSummary> InspectBag(const std::string& bag_path);

// A table for people: one row per topic, then the stamp problems.
std::string FormatBagSummary(const io::BagSummary& summary);
// JSON with the keys of SPEC §9 ("duration_s", "start_s", "end_s", "topics": [{"name",
// "type", "count", "rate_hz"}]) plus the other figures of the table.
std::string BagSummaryToJson(const io::BagSummary& summary);

// `inspect --rig R [BAG]`: the IMU's gravity direction under the rig (imu/mounting_check.h).
struct RigGravity {
  std::string rig_path;
  std::string imu_topic;
  // Where a level IMU at rest reads +g, in the IMU's axes (robot +z under the rig).
  Eigen::Vector3d expected_specific_force_imu = Eigen::Vector3d::UnitZ();
  // With a bag: the mean specific force of its IMU topic in the robot frame.
  std::optional<imu::GravityDirection> measured;
  Status mounting = Status::Ok();  // CheckImuMounting's verdict on `measured`
};
StatusOr<RigGravity> InspectRigGravity(const std::string& rig_path, const std::string& bag_path);
std::string FormatRigGravity(const RigGravity& gravity);

// `inspect BAG --rig R`: the bag against the rig before a long run (issue 18). For each topic
// the rig names (imu, odometry, image, depth, camera_info): found, its type, count and rate;
// the first image and depth message decoded (encoding, size, valid depth); CameraInfo against
// the image size and the rig's camera; a distortion roughlabel does not correct.
struct RigTopicCheck {
  std::string role;    // imu, odometry, image, depth, camera_info
  std::string topic;   // as the rig names it
  std::string detail;  // what was found, for people
  bool ok = true;
};
struct RigTopicsReport {
  std::string rig_path;
  std::vector<RigTopicCheck> checks;
  int problems = 0;
};
StatusOr<RigTopicsReport> InspectRigTopics(const std::string& rig_path,
                                           const std::string& bag_path);
std::string FormatRigTopics(const RigTopicsReport& report);

}  // namespace roughlabel::pipeline
