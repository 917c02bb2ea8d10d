#include "roughlabel/pipeline/inspect_bag.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "roughlabel/io/rig_io.h"

namespace roughlabel::pipeline {

StatusOr<io::BagSummary> InspectBag(const std::string& bag_path) {
  ROUGHLABEL_ASSIGN_OR_RETURN(auto reader, io::BagReader::Open(bag_path));
  return reader->Summarize();
}

namespace {

std::string Printf(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Printf(const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  return buffer;
}

}  // namespace

std::string FormatBagSummary(const io::BagSummary& s) {
  std::ostringstream out;
  out << "bag:         " << s.path << "\n";
  out << Printf("size:        %.1f MB, compression %s\n", s.size_bytes / 1e6,
                s.compression.c_str());
  out << Printf("time:        %.3f .. %.3f s (bag time), duration %.3f s\n", s.start_s, s.end_s,
                s.duration_s);
  out << Printf("%-40s %-28s %7s %9s %10s %10s %9s\n", "topic", "type", "count", "rate_hz",
                "first_s", "last_s", "max_gap_s");
  for (const auto& t : s.topics) {
    out << Printf("%-40s %-28s %7d %9.3f %10.3f %10.3f %9.4f\n", t.name.c_str(), t.type.c_str(),
                  t.count, t.rate_hz, t.first_stamp_s, t.last_stamp_s, t.largest_gap_s);
  }
  out << "stamps (header stamp order; offset = header stamp - bag receive time):\n";
  for (const auto& t : s.topics) {
    out << Printf(
        "  %-38s %s out_of_order %d, duplicates %d, zero %d, offset mean %+.4f s, "
        "max |offset| %.4f s\n",
        t.name.c_str(), t.has_header ? "header" : "receive", t.stamps.out_of_order,
        t.stamps.duplicates, t.stamps.zero_stamps, t.mean_header_minus_receive_s,
        t.max_abs_header_minus_receive_s);
  }
  return out.str();
}

std::string BagSummaryToJson(const io::BagSummary& s) {
  nlohmann::ordered_json j;
  j["path"] = s.path;
  j["size_bytes"] = s.size_bytes;
  j["compression"] = s.compression;
  j["duration_s"] = s.duration_s;
  j["start_s"] = s.start_s;
  j["end_s"] = s.end_s;
  j["topics"] = nlohmann::ordered_json::array();
  for (const auto& t : s.topics) {
    nlohmann::ordered_json tj;
    tj["name"] = t.name;
    tj["type"] = t.type;
    tj["count"] = t.count;
    tj["rate_hz"] = t.rate_hz;
    tj["first_stamp_s"] = t.first_stamp_s;
    tj["last_stamp_s"] = t.last_stamp_s;
    tj["largest_gap_s"] = t.largest_gap_s;
    tj["stamp_source"] = t.has_header ? "header" : "receive";
    tj["out_of_order"] = t.stamps.out_of_order;
    tj["duplicates"] = t.stamps.duplicates;
    tj["zero_stamps"] = t.stamps.zero_stamps;
    tj["mean_header_minus_receive_s"] = t.mean_header_minus_receive_s;
    tj["max_abs_header_minus_receive_s"] = t.max_abs_header_minus_receive_s;
    j["topics"].push_back(tj);
  }
  return j.dump(2) + "\n";
}

StatusOr<RigGravity> InspectRigGravity(const std::string& rig_path, const std::string& bag_path) {
  auto rig = io::LoadRig(rig_path);
  if (!rig.ok()) return rig.status().WithContext("--rig");
  RigGravity g;
  g.rig_path = rig_path;
  g.imu_topic = rig->topics.imu;
  const Eigen::Matrix3d robot_from_imu = rig->imu_from_robot.linear().transpose();
  g.expected_specific_force_imu = imu::ExpectedSpecificForceImu(robot_from_imu);
  if (bag_path.empty()) return g;
  ROUGHLABEL_ASSIGN_OR_RETURN(auto reader, io::BagReader::Open(bag_path));
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto samples, reader->ReadImu(rig->topics.imu));
  g.measured = imu::MeasureGravityDirection(samples, robot_from_imu);
  g.mounting =
      imu::CheckImuMounting(*g.measured, "IMU topic " + g.imu_topic, imu::ImuMountingOptions());
  return g;
}

std::string FormatRigGravity(const RigGravity& g) {
  const Eigen::Vector3d& e = g.expected_specific_force_imu;
  std::string out = Printf(
      "imu gravity: rig %s puts robot +z (up) along imu (%.3f, %.3f, %.3f), i.e. imu %s: a level "
      "IMU at rest should read +g there\n",
      g.rig_path.c_str(), e.x(), e.y(), e.z(), imu::NearestAxisName(e).c_str());
  if (!g.measured) return out;
  const imu::GravityDirection& m = *g.measured;
  if (m.samples == 0 || !std::isfinite(m.angle_from_up_deg)) {
    return out + "imu gravity: no finite IMU samples on " + g.imu_topic + " to measure\n";
  }
  const Eigen::Vector3d& f = m.mean_specific_force_robot_mps2;
  out += Printf(
      "imu gravity: measured mean specific force on %s in the robot frame (%.3f, %.3f, %.3f) "
      "m/s^2, robot %s, %.1f deg from +z (%d samples): %s\n",
      g.imu_topic.c_str(), f.x(), f.y(), f.z(), imu::NearestAxisName(f).c_str(),
      m.angle_from_up_deg, m.samples, g.mounting.ok() ? "ok" : "WRONG");
  if (!g.mounting.ok()) out += "imu gravity: " + g.mounting.message() + "\n";
  return out;
}

}  // namespace roughlabel::pipeline
