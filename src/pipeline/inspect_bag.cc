#include "roughlabel/pipeline/inspect_bag.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "roughlabel/geometry/lens_distortion.h"
#include "roughlabel/geometry/stereo_depth.h"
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

namespace {

const io::TopicSummary* FindTopic(const io::BagSummary& bag, const std::string& name) {
  for (const auto& t : bag.topics) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

// Found, of one of `types`: "type, N messages at R Hz"; else a problem.
RigTopicCheck TopicPresence(const io::BagSummary& bag, const std::string& role,
                            const std::string& topic, const std::vector<std::string>& types) {
  RigTopicCheck c{role, topic, "", true};
  const io::TopicSummary* t = FindTopic(bag, topic);
  if (t == nullptr) {
    c.ok = false;
    c.detail = "not in the bag (set it in the rig's topics or with --topic_" + role + ")";
    return c;
  }
  bool known = false;
  std::string list;
  for (const auto& type : types) {
    known = known || t->type == type;
    list += (list.empty() ? "" : " or ") + type;
  }
  c.detail = Printf("%s, %d messages at %.2f Hz", t->type.c_str(), t->count, t->rate_hz);
  if (!known) {
    c.ok = false;
    c.detail += " (expected " + list + ")";
  } else if (t->stamps.zero_stamps > 0) {
    c.detail += Printf("; %d zero header stamps (bag receive time used)", t->stamps.zero_stamps);
  }
  return c;
}

// The first message decoded: encoding, size, and for depth the valid fraction.
void DecodeFirst(const io::BagReader& reader, bool depth, RigTopicCheck* c, cv::Size* size) {
  const auto frame = reader.FirstFrame(c->topic, depth);
  if (!frame.ok()) {
    c->ok = false;
    c->detail += "; first message: " + frame.status().message();
    return;
  }
  if (!frame->has_value()) return;
  const cv::Mat& image = (*frame)->image;
  *size = image.size();
  c->detail += "; " + (*frame)->encoding + Printf(" -> %dx%d ", image.cols, image.rows);
  if (!depth) {
    c->detail += image.channels() == 3 ? "RGB" : "mono";
    return;
  }
  int valid = 0;
  for (int r = 0; r < image.rows; ++r) {
    for (int col = 0; col < image.cols; ++col) valid += std::isfinite(image.at<float>(r, col));
  }
  c->detail += Printf("depth, %.0f %% valid", 100.0 * valid / std::max(1, image.rows * image.cols));
}

}  // namespace

StatusOr<RigTopicsReport> InspectRigTopics(const std::string& rig_path,
                                           const std::string& bag_path) {
  auto rig = io::LoadRig(rig_path);
  if (!rig.ok()) return rig.status().WithContext("--rig");
  ROUGHLABEL_ASSIGN_OR_RETURN(auto reader, io::BagReader::Open(bag_path));
  ROUGHLABEL_ASSIGN_OR_RETURN(const io::BagSummary bag, reader->Summarize());
  RigTopicsReport report;
  report.rig_path = rig_path;
  const RigTopics& t = rig->topics;
  report.checks.push_back(TopicPresence(bag, "imu", t.imu, {"sensor_msgs/Imu"}));
  report.checks.push_back(
      TopicPresence(bag, "odom", t.odom, {"nav_msgs/Odometry", "geometry_msgs/TwistStamped"}));
  const std::vector<std::string> images = {"sensor_msgs/Image", "sensor_msgs/CompressedImage"};
  cv::Size image_size, depth_size;
  RigTopicCheck image = TopicPresence(bag, "image", t.image, images);
  if (image.ok) DecodeFirst(*reader, false, &image, &image_size);
  report.checks.push_back(image);
  if (!t.depth.empty()) {
    RigTopicCheck depth = TopicPresence(bag, "depth", t.depth, images);
    if (depth.ok) DecodeFirst(*reader, true, &depth, &depth_size);
    if (depth.ok && !image_size.empty() && !depth_size.empty() && depth_size != image_size) {
      depth.ok = false;
      depth.detail += Printf(" (the image is %dx%d: depth must be aligned with it)",
                             image_size.width, image_size.height);
    }
    report.checks.push_back(depth);
  }
  RigTopicCheck info{"camera_info", t.camera_info, "", true};
  // A lens (the CameraInfo's, or the rig's when there is none): what read will rectify.
  auto describe_lens = [&info](const std::string& model_name, const std::vector<double>& D) {
    std::string d;
    for (double v : D) d += (d.empty() ? "" : ", ") + Printf("%g", v);
    info.detail += "; distortion " + model_name + " [" + d + "]";
    const auto model = geometry::ParseDistortionModel(model_name);
    if (model.ok()) {
      info.detail += ": rectified at read (docs/labeler.md)";
    } else {
      info.ok = false;
      info.detail +=
          ": " + model.status().message() + "; record the rectified topic (image_rect) instead";
    }
  };
  const auto camera_info = reader->ReadCameraInfo(t.camera_info);
  if (!camera_info.ok()) {
    info.ok = false;
    info.detail = camera_info.status().message();
  } else if (!camera_info->has_value()) {
    info.detail = "none: the rig's camera is used (" + Printf("%dx%d fx %.1f fy %.1f)",
                                                              rig->camera.width, rig->camera.height,
                                                              rig->camera.fx, rig->camera.fy);
    io::CameraInfoData rig_lens;
    rig_lens.D = rig->distortion_coeffs;
    if (rig_lens.distorted()) describe_lens(rig->distortion_model, rig->distortion_coeffs);
  } else {
    const io::CameraInfoData& c = **camera_info;
    info.detail = Printf("%dx%d fx %.2f fy %.2f cx %.2f cy %.2f", c.width, c.height, c.P(0, 0),
                         c.P(1, 1), c.P(0, 2), c.P(1, 2));
    if (!image_size.empty() && (c.width != image_size.width || c.height != image_size.height)) {
      info.ok = false;
      info.detail += Printf(" but the image is %dx%d", image_size.width, image_size.height);
    }
    const PinholeCamera& r = rig->camera;
    if (r.valid() && (std::fabs(r.fx - c.P(0, 0)) > 0.5 || std::fabs(r.fy - c.P(1, 1)) > 0.5 ||
                      std::fabs(r.cx - c.P(0, 2)) > 0.5 || std::fabs(r.cy - c.P(1, 2)) > 0.5 ||
                      r.width != c.width || r.height != c.height)) {
      info.detail += Printf(
          "; the rig's camera differs (%dx%d fx %.2f fy %.2f cx %.2f cy %.2f): "
          "CameraInfo is used",
          r.width, r.height, r.fx, r.fy, r.cx, r.cy);
    }
    if (c.distorted()) describe_lens(c.distortion_model, c.D);
  }
  report.checks.push_back(info);
  if (!t.right_image.empty()) {
    // Stereo depth (issue 18): the right image at the left's size, and a baseline in its P.
    RigTopicCheck right = TopicPresence(bag, "right_image", t.right_image, images);
    cv::Size right_size;
    if (right.ok) DecodeFirst(*reader, false, &right, &right_size);
    if (right.ok && !image_size.empty() && right_size != image_size) {
      right.ok = false;
      right.detail += Printf(" (the left image is %dx%d: a stereo pair needs one size)",
                             image_size.width, image_size.height);
    }
    report.checks.push_back(right);
    RigTopicCheck right_info{"right_info", t.right_camera_info, "", true};
    const auto r = reader->ReadCameraInfo(t.right_camera_info);
    if (!r.ok() || !r->has_value()) {
      right_info.ok = false;
      right_info.detail = !r.ok() ? r.status().message()
                                  : "missing: stereo depth needs the right camera's P (baseline)";
    } else {
      const auto baseline = geometry::BaselineFromRightProjection((*r)->P);
      right_info.ok = baseline.ok();
      right_info.detail = baseline.ok()
                              ? Printf("baseline %.4f m (P[3] = %.3f)", *baseline, (*r)->P(0, 3))
                              : baseline.status().message();
      if (!t.depth.empty()) right_info.detail += "; the rig's depth topic is used, not stereo";
    }
    report.checks.push_back(right_info);
  }
  for (const auto& c : report.checks) report.problems += c.ok ? 0 : 1;
  return report;
}

std::string FormatRigTopics(const RigTopicsReport& r) {
  std::string out = "rig topics (" + r.rig_path + "):\n";
  for (const auto& c : r.checks) {
    out += Printf("  %-11s %-36s %s %s\n", c.role.c_str(), c.topic.c_str(),
                  c.ok ? "ok     " : "PROBLEM", c.detail.c_str());
  }
  out += r.problems == 0 ? "rig topics: ok\n" : Printf("rig topics: %d problem(s)\n", r.problems);
  return out;
}

}  // namespace roughlabel::pipeline
