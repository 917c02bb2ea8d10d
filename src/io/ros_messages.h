// Internal to io: conversions between ROS messages and roughlabel's plain data.
#pragma once

#include <ros/time.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <opencv2/core.hpp>
#include <string>

#include "roughlabel/core/status.h"

namespace roughlabel::io::internal {

inline double ToSeconds(const ros::Time& t) { return t.toSec(); }
// Nearest ros::Time to `seconds` (>= 0).
ros::Time ToRosTime(double seconds);

// Decodes a sensor_msgs/Image (rgb8, bgr8, mono8, 32FC1, 16UC1) into the conventions of
// ImageFrame. `where` names the topic/message for error messages.
StatusOr<cv::Mat> DecodeImage(const sensor_msgs::Image& msg, const std::string& where);
// Decodes a jpeg/png sensor_msgs/CompressedImage into RGB (or mono) 8 bit.
StatusOr<cv::Mat> DecodeCompressedImage(const sensor_msgs::CompressedImage& msg,
                                        const std::string& where);

// Compression of the chunks of a bag file ("none", "bz2", "lz4", or "bz2+lz4"), read from
// the chunk record headers without decompressing anything.
StatusOr<std::string> ScanChunkCompression(const std::string& path);

}  // namespace roughlabel::io::internal
