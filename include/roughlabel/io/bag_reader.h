// Streaming reader of ROS1 bags (SPEC §2) on top of Debian's rosbag_storage.
// Messages come out in header-stamp order; images are decoded one at a time, so a bag of
// hundreds of gigabytes is read in bounded memory. Stamp problems are counted, never hidden.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"

namespace roughlabel::io {

// One decoded sensor_msgs/Image or sensor_msgs/CompressedImage.
struct ImageFrame {
  int index = 0;         // 0-based position among the topic's messages, in stamp order
  double stamp_s = 0.0;  // header stamp (bag receive time where the header stamp is zero)
  // Colour: CV_8UC3 in RGB order (rgb8, bgr8 and jpeg/png are converted), or CV_8UC1 (mono8).
  // Depth: CV_32FC1 in metres (16UC1 millimetres are converted); invalid = NaN (0 becomes NaN).
  cv::Mat image;
  std::string encoding;  // as in the message: rgb8, bgr8, mono8, 32FC1, 16UC1, jpeg, png
};

// sensor_msgs/CameraInfo.
struct CameraInfoData {
  double stamp_s = 0.0;
  int width = 0;
  int height = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();
  std::string distortion_model;  // as published ("plumb_bob", "equidistant", "" ...)
  std::vector<double> D;         // its coefficients
  // Any non-zero coefficient: the image is not rectified (roughlabel assumes it is).
  bool distorted() const {
    for (double d : D) {
      if (d != 0.0) return true;
    }
    return false;
  }
};

// What `inspect` reports for one topic.
struct TopicSummary {
  std::string name;
  std::string type;  // e.g. sensor_msgs/Imu
  int count = 0;
  double rate_hz = 0.0;  // (count - 1) / (last - first), 0 for fewer than two messages
  double first_stamp_s = 0.0;
  double last_stamp_s = 0.0;
  double largest_gap_s = 0.0;  // largest difference of consecutive stamps, in stamp order
  bool has_header = false;     // stamps are header stamps (else bag receive times)
  StampStats stamps;
  double mean_header_minus_receive_s = 0.0;  // header stamp - bag receive time
  double max_abs_header_minus_receive_s = 0.0;
};

struct BagSummary {
  std::string path;
  uint64_t size_bytes = 0;
  std::string compression;  // none, bz2, lz4 or mixed
  double start_s = 0.0;     // bag receive time of the first message
  double end_s = 0.0;
  double duration_s = 0.0;
  std::vector<TopicSummary> topics;  // sorted by name
};

class BagReader {
 public:
  // Opens `path`; a missing, truncated or corrupt file is an error naming it.
  static StatusOr<std::unique_ptr<BagReader>> Open(const std::string& path);
  ~BagReader();
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  const std::string& path() const { return path_; }
  uint64_t size_bytes() const;

  // (topic, type) of every connection, sorted by topic.
  std::vector<std::pair<std::string, std::string>> Topics() const;
  // Error unless `topic` exists with one of `types`; the message names the topics present.
  Status RequireTopic(const std::string& topic, const std::vector<std::string>& types) const;

  // Reads every message once: counts, rates, gaps, stamp problems (for `inspect`).
  StatusOr<BagSummary> Summarize() const;

  // sensor_msgs/Imu, sorted by stamp. `stats` (optional) receives the stamp problems.
  StatusOr<std::vector<ImuSample>> ReadImu(const std::string& topic,
                                           StampStats* stats = nullptr) const;
  // nav_msgs/Odometry or geometry_msgs/TwistStamped, sorted by stamp.
  StatusOr<std::vector<SpeedSample>> ReadSpeed(const std::string& topic,
                                               StampStats* stats = nullptr) const;
  // The first sensor_msgs/CameraInfo on `topic`; nullopt when the bag has no such topic.
  StatusOr<std::optional<CameraInfoData>> ReadCameraInfo(const std::string& topic) const;
  // The first message of an image topic, decoded as a camera image (or as depth); nullopt when
  // the topic has no message; an error naming the topic when it cannot be decoded.
  StatusOr<std::optional<ImageFrame>> FirstFrame(const std::string& topic, bool depth) const;
  // Stamps of the messages on an image topic, in stamp order, without decoding pixels.
  StatusOr<std::vector<double>> ReadStamps(const std::string& topic,
                                           StampStats* stats = nullptr) const;

  // Decodes the images of `image_topic` one at a time, in stamp order, and calls `visit` with
  // each, paired with the depth image on `depth_topic` whose stamp is nearest (within
  // `max_pair_dt_s`; nullptr when there is none or `depth_topic` is empty). Stops at the
  // first error `visit` returns. Frames are reordered by stamp within a small window; a
  // frame later than the window can fix is still delivered and counted as out of order.
  // With `paired_is_depth` false the second topic is decoded as a camera image instead (the
  // right image of a stereo pair, issue 18).
  using FrameVisitor = std::function<Status(const ImageFrame& image, const ImageFrame* depth)>;
  Status ForEachFrame(const std::string& image_topic, const std::string& depth_topic,
                      const FrameVisitor& visit, double max_pair_dt_s = 0.02,
                      StampStats* stats = nullptr, bool paired_is_depth = true) const;

 private:
  struct Impl;
  explicit BagReader(std::unique_ptr<Impl> impl, std::string path);
  std::unique_ptr<Impl> impl_;
  std::string path_;
};

}  // namespace roughlabel::io
