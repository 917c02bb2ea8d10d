// Writes ROS1 bags with rosbag_storage: the simulator's output and the tests' fixtures.
// The bag is written to "<path>.tmp" and renamed to `path` by Close(), so a crash or an
// error never leaves a half-written bag under the final name.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"

namespace roughlabel::io {

enum class BagCompression { kNone, kBz2, kLz4 };

class BagWriter {
 public:
  static StatusOr<std::unique_ptr<BagWriter>> Create(
      const std::string& path, BagCompression compression = BagCompression::kNone);
  ~BagWriter();  // without Close(): the temporary file is removed
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  // `receive_s` is the bag (record) time; < 0 means "the header stamp".
  Status WriteImu(const std::string& topic, const ImuSample& sample,
                  const std::string& frame_id = "imu", double receive_s = -1.0);
  // nav_msgs/Odometry with twist.linear.x = speed, twist.angular.z = yaw rate.
  Status WriteOdometry(const std::string& topic, const SpeedSample& sample,
                       const std::string& frame_id = "odom", double receive_s = -1.0);
  Status WriteTwistStamped(const std::string& topic, const SpeedSample& sample,
                           const std::string& frame_id = "base_link", double receive_s = -1.0);
  // sensor_msgs/Image. `image` must match `encoding` (bytes written as given): rgb8/bgr8
  // CV_8UC3, rgba8/bgra8 CV_8UC4, mono8 and bayer_rggb8/bggr8/gbrg8/grbg8 CV_8UC1, 32FC1
  // CV_32FC1, 16UC1/mono16 CV_16UC1.
  Status WriteImage(const std::string& topic, double stamp_s, const cv::Mat& image,
                    const std::string& encoding, const std::string& frame_id = "camera",
                    double receive_s = -1.0);
  // sensor_msgs/CompressedImage of an RGB CV_8UC3 (or mono) image; format "jpeg" or "png".
  Status WriteCompressedImage(const std::string& topic, double stamp_s, const cv::Mat& rgb,
                              const std::string& format, const std::string& frame_id = "camera",
                              double receive_s = -1.0);
  // compressed_depth_image_transport's CompressedImage of a CV_32FC1 depth image (m, NaN =
  // invalid) as `encoding` "16UC1" (PNG of millimetres; beyond 65.535 m invalid) or "32FC1"
  // (PNG of inverse depth, v = A / z + B with A = q (q + 1), B = 1 - A / depth_max_m, q = 100
  // as the ROS default; depth at or beyond depth_max_m invalid).
  Status WriteCompressedDepth(const std::string& topic, double stamp_s, const cv::Mat& depth_m,
                              const std::string& encoding, double depth_max_m,
                              const std::string& frame_id = "camera", double receive_s = -1.0);
  // `distortion_model` and `D` as a driver publishes them (default: a rectified plumb_bob
  // camera, D = 5 zeros).
  Status WriteCameraInfo(const std::string& topic, double stamp_s, int width, int height,
                         const Eigen::Matrix3d& K, const Eigen::Matrix<double, 3, 4>& P,
                         const std::string& frame_id = "camera", double receive_s = -1.0,
                         const std::string& distortion_model = "plumb_bob",
                         const std::vector<double>& D = std::vector<double>(5, 0.0));

  // Finishes the bag and renames it into place.
  Status Close();

 private:
  struct Impl;
  explicit BagWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace roughlabel::io
