// Flags shared by several commands; command-specific flags live in <command>_command.cc.
#pragma once

#include <gflags/gflags.h>

#include <string>

#include "roughlabel/core/rig.h"

DECLARE_string(bag);
DECLARE_string(rig);
DECLARE_string(out);
DECLARE_bool(json);
DECLARE_int32(threads);
DECLARE_int32(seed);
DECLARE_bool(overwrite);
DECLARE_string(topic_imu);
DECLARE_string(topic_odom);
DECLARE_string(topic_image);
DECLARE_string(topic_depth);
DECLARE_string(topic_camera_info);
DECLARE_string(topic_right_image);
DECLARE_string(topic_right_camera_info);
DECLARE_bool(verbose);

namespace roughlabel::apps {

// The --topic_* flags as overrides of a rig's topics ("" = keep the rig's).
RigTopics TopicOverrideFlags();
// --threads for an Options field whose default is `struct_default`: the struct's value unless
// the flag is given; 0 = every core (ResolveThreads), above kMaxThreads capped. main refuses
// a negative value (CheckSharedFlags).
int ThreadsFlag(int struct_default);
// The shared flags' own ranges (--threads >= 0, --seed >= 0): "" or the one-line reason.
std::string CheckSharedFlags();

}  // namespace roughlabel::apps
