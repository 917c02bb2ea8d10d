// Internal to io: deserializing a ROS1 message from untrusted bytes (a bag record) without
// trusting its array lengths. ros::serialization resizes a std::vector to the length the
// bytes claim before it checks that the bytes are there, so a 100-byte message can make it
// allocate 4 GB; BoundedIStream refuses a length larger than the bytes left first.
#pragma once

#include <ros/serialization.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "roughlabel/core/status.h"

namespace roughlabel::io::internal {

class BoundedIStream : public ros::serialization::IStream {
 public:
  BoundedIStream(uint8_t* data, uint32_t count) : ros::serialization::IStream(data, count) {}

  // The generated message serializers call next() on every member with this stream type.
  template <typename T>
  void next(T& t) {
    ros::serialization::deserialize(*this, t);
  }
  template <typename E, typename A>
  void next(std::vector<E, A>& v) {
    uint32_t len = 0;
    if (getLength() >= sizeof(len)) std::memcpy(&len, getData(), sizeof(len));
    // Each element takes at least one byte (sizeof(E) for numbers).
    const uint64_t min_bytes =
        static_cast<uint64_t>(len) * (std::is_arithmetic_v<E> ? sizeof(E) : 1);
    if (min_bytes > getLength() - std::min<uint32_t>(getLength(), sizeof(len))) {
      throw ros::serialization::StreamOverrunException(
          "an array claims " + std::to_string(len) + " elements but only " +
          std::to_string(getLength()) + " bytes are left");
    }
    ros::serialization::deserialize(*this, v);
  }
};

// Deserializes `size` bytes into `msg`; an error (not an exception) for bytes that do not
// hold a whole message. Trailing bytes are ignored, as rosbag does.
template <typename M>
Status DeserializeMessage(const uint8_t* data, size_t size, M* msg, const std::string& where) {
  if (size > UINT32_MAX) return Status::Error(where + ": message larger than 4 GB");
  try {
    BoundedIStream stream(const_cast<uint8_t*>(data), static_cast<uint32_t>(size));
    ros::serialization::Serializer<M>::read(stream, *msg);
  } catch (const std::exception& e) {
    return Status::Error(where + ": corrupt message (" + std::string(e.what()) + ")");
  }
  return Status::Ok();
}

}  // namespace roughlabel::io::internal
