// Flags shared by several commands; command-specific flags live in <command>_command.cc.
#pragma once

#include <gflags/gflags.h>

DECLARE_string(bag);
DECLARE_string(rig);
DECLARE_string(out);
DECLARE_bool(json);
DECLARE_int32(threads);
DECLARE_int32(seed);
DECLARE_string(topic_imu);
DECLARE_string(topic_odom);
DECLARE_string(topic_image);
DECLARE_string(topic_depth);
DECLARE_string(topic_camera_info);
