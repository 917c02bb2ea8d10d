#include "flags.h"

#include <iostream>
#include <string>
#include <utility>

#include "commands.h"
#include "option_flags.h"
#include "roughlabel/core/options_check.h"

DEFINE_string(bag, "", "Input ROS1 bag.");
DEFINE_string(rig, "", "Rig YAML (SPEC §2) or Kalibr camchain-imucam.yaml.");
DEFINE_string(out, "", "Output directory (or file, for calibrate).");
DEFINE_bool(json, false, "Print machine-readable JSON instead of a table.");
DEFINE_int32(threads, 1,
             "Worker threads (0 = all cores); without the flag, each command's own default.");
DEFINE_int32(seed, 1, "Seed for every random choice.");
DEFINE_bool(overwrite, false,
            "Replace the outputs of an earlier run in --out (only files the tool wrote there; "
            "every other file is kept).");
DEFINE_string(topic_imu, "", "Override the rig's IMU topic.");
DEFINE_string(topic_odom, "", "Override the rig's odometry (or TwistStamped) topic.");
DEFINE_string(topic_image, "", "Override the rig's RGB image topic.");
DEFINE_string(topic_depth, "", "Override the rig's depth image topic.");
DEFINE_string(topic_camera_info, "", "Override the rig's CameraInfo topic.");
DEFINE_string(topic_right_image, "", "Override the rig's right (stereo) image topic.");
DEFINE_string(topic_right_camera_info, "", "Override the rig's right CameraInfo topic.");
DEFINE_bool(verbose, false,
            "Also show the libraries' own log output (ROS, PCL, OpenCV, libpng, Ceres, glog) on "
            "stderr; without it stderr carries only roughlabel's messages.");

namespace roughlabel::apps {

int Fail(const std::string& command, const std::string& message) {
  std::cerr << "roughlabel " << command << ": " << message << "\n";
  return 1;
}

std::string WithFlagNames(const std::string& message, const FieldFlags& fields) {
  std::string out = message;
  for (const auto& [field, flag] : fields) {
    const std::string quoted = "`" + field + "`";
    for (size_t at = out.find(quoted); at != std::string::npos; at = out.find(quoted, at)) {
      out.replace(at, quoted.size(), "--" + flag);
      at += flag.size() + 2;
    }
  }
  return out;
}

bool FlagGiven(const char* name) {
  gflags::CommandLineFlagInfo info;
  return gflags::GetCommandLineFlagInfo(name, &info) && !info.is_default;
}

RigTopics TopicOverrideFlags() {
  return {FLAGS_topic_imu,
          FLAGS_topic_odom,
          FLAGS_topic_image,
          FLAGS_topic_depth,
          FLAGS_topic_camera_info,
          FLAGS_topic_right_image,
          FLAGS_topic_right_camera_info};
}

std::string CheckSharedFlags() {
  if (FLAGS_threads < 0) {
    return "--threads must be >= 0 (0 = every core; got " + std::to_string(FLAGS_threads) + ")";
  }
  if (FLAGS_seed < 0) return "--seed must be >= 0 (got " + std::to_string(FLAGS_seed) + ")";
  return "";
}

int ThreadsFlag(int struct_default) {
  return FlagGiven("threads") ? ResolveThreads(FLAGS_threads) : struct_default;
}

}  // namespace roughlabel::apps
