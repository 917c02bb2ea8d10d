// Fuzzes the ROS message decoders: the first byte picks sensor_msgs/Image, CompressedImage,
// CameraInfo, Imu or nav_msgs/Odometry; the rest is deserialized the way BagReader
// deserializes a bag record (ros_deserialize.h) and converted to plain data (ros_messages.h).
#include <cstddef>
#include <cstdint>

#include "ros_deserialize.h"
#include "ros_messages.h"

namespace {

using namespace roughlabel::io::internal;

template <typename M>
bool Read(const uint8_t* data, size_t size, M* msg) {
  return DeserializeMessage(data, size, msg, "fuzz").ok();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t* body = data + 1;
  const size_t n = size - 1;
  switch (data[0] % 5) {
    case 0: {
      sensor_msgs::Image msg;
      if (Read(body, n, &msg)) (void)DecodeImage(msg, "fuzz");
      break;
    }
    case 1: {
      sensor_msgs::CompressedImage msg;
      if (Read(body, n, &msg)) (void)DecodeCompressedImage(msg, "fuzz");
      break;
    }
    case 2: {
      sensor_msgs::CameraInfo msg;
      if (Read(body, n, &msg)) (void)CameraInfoFromMessage(msg, "fuzz");
      break;
    }
    case 3: {
      sensor_msgs::Imu msg;
      if (Read(body, n, &msg)) (void)ImuFromMessage(msg);
      break;
    }
    default: {
      nav_msgs::Odometry msg;
      if (Read(body, n, &msg)) (void)SpeedFromOdometry(msg);
      break;
    }
  }
  return 0;
}
