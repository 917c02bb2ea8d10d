// Internal to io: conversions between ROS messages and roughlabel's plain data.
#pragma once

#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>

#include <opencv2/core.hpp>
#include <string>

#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"
#include "roughlabel/io/bag_reader.h"

namespace roughlabel::io::internal {

inline double ToSeconds(const ros::Time& t) { return t.toSec(); }
// Nearest ros::Time to `seconds` (>= 0).
ros::Time ToRosTime(double seconds);

// What an image message is read as: a camera image (RGB or mono 8 bit) or depth (CV_32FC1
// metres, NaN where invalid).
enum class ImageRole { kColour, kDepth };

// Decodes a sensor_msgs/Image into the conventions of ImageFrame. Camera images: rgb8, bgr8,
// rgba8, bgra8 (-> RGB), bayer_rggb8 / bggr8 / gbrg8 / grbg8 (demosaiced -> RGB), mono8,
// mono16 (-> mono8, the high byte). Depth: 32FC1 (m), 16UC1 / mono16 (mm); 0, negative, inf
// -> NaN. `where` names the topic/message for error messages.
StatusOr<cv::Mat> DecodeImage(const sensor_msgs::Image& msg, const std::string& where,
                              ImageRole role = ImageRole::kColour);
// Decodes a jpeg/png sensor_msgs/CompressedImage into RGB (or mono) 8 bit; as depth, also
// compressed_depth_image_transport's "16UC1; compressedDepth [png]" (PNG of millimetres) and
// "32FC1; compressedDepth [png]" (PNG of quantised inverse depth, z = A / (v - B) with A, B
// in the 12-byte header before the PNG; v = 0 is invalid). RVL is refused with a reason.
StatusOr<cv::Mat> DecodeCompressedImage(const sensor_msgs::CompressedImage& msg,
                                        const std::string& where,
                                        ImageRole role = ImageRole::kColour);

// The accelerometer and gyro of a sensor_msgs/Imu (t_s = its header stamp).
ImuSample ImuFromMessage(const sensor_msgs::Imu& msg);
// twist.linear.x and twist.angular.z of a nav_msgs/Odometry (t_s = its header stamp).
SpeedSample SpeedFromOdometry(const nav_msgs::Odometry& msg);
// A sensor_msgs/CameraInfo as plain data; an error naming `where` and the field when its size
// is not in [1, 100000], K, P or D hold a non-finite number, or K and P both lack fx, fy > 0.
// A zero P (some drivers) becomes [K | 0].
StatusOr<CameraInfoData> CameraInfoFromMessage(const sensor_msgs::CameraInfo& msg,
                                               const std::string& where);

// Compression of the chunks of a bag file ("none", "bz2", "lz4", or "bz2+lz4"), read from
// the chunk record headers without decompressing anything.
StatusOr<std::string> ScanChunkCompression(const std::string& path);

// Walks the bag's top-level records (file header, chunks, index, connections) and refuses
// one whose header fields overrun it: rosbag's own parser (ros::Header::parse) reads past
// its buffer on such a record. Records inside chunks are left to rosbag.
Status CheckRecordHeaders(const std::string& path);

}  // namespace roughlabel::io::internal
