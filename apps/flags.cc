#include "flags.h"

#include <iostream>

#include "commands.h"

DEFINE_string(bag, "", "Input ROS1 bag.");
DEFINE_string(rig, "", "Rig YAML (SPEC §2) or Kalibr camchain-imucam.yaml.");
DEFINE_string(out, "", "Output directory (or file, for calibrate).");
DEFINE_bool(json, false, "Print machine-readable JSON instead of a table.");
DEFINE_int32(threads, 1, "Worker threads (0 = all cores).");
DEFINE_int32(seed, 1, "Seed for every random choice.");
DEFINE_string(topic_imu, "", "Override the rig's IMU topic.");
DEFINE_string(topic_odom, "", "Override the rig's odometry (or TwistStamped) topic.");
DEFINE_string(topic_image, "", "Override the rig's RGB image topic.");
DEFINE_string(topic_depth, "", "Override the rig's depth image topic.");
DEFINE_string(topic_camera_info, "", "Override the rig's CameraInfo topic.");

namespace roughlabel::apps {

int Fail(const std::string& command, const std::string& message) {
  std::cerr << "roughlabel " << command << ": " << message << "\n";
  return 1;
}

}  // namespace roughlabel::apps
