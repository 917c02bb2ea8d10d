#include "roughlabel/io/bag_writer.h"

#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "image_codecs.h"
#include "ros_messages.h"

namespace roughlabel::io {

using internal::ToRosTime;

struct BagWriter::Impl {
  // On the heap: after a failed write or close, rosbag::Bag's destructor would close() again
  // and throw out of a destructor (std::terminate). A failed bag is abandoned instead (its
  // memory and file handle leak, once, on an error path) and the temporary file removed.
  std::unique_ptr<rosbag::Bag> bag = std::make_unique<rosbag::Bag>();
  std::string path;
  std::string temp_path;
  bool open = false;
  uint32_t seq = 0;

  // After an exception from rosbag: the bag cannot be finished; drop it and its file.
  void Abandon() {
    open = false;
    (void)bag.release();  // NOLINT: intentionally leaked, see above
    std::remove(temp_path.c_str());
  }

  template <typename Msg>
  Status Write(const std::string& topic, double stamp_s, double receive_s, Msg* msg,
               const std::string& frame_id) {
    if (!open) return Status::Error("bag " + path + " is already closed");
    if (stamp_s < 0.0) return Status::Error(topic + ": negative stamp " + std::to_string(stamp_s));
    msg->header.stamp = ToRosTime(stamp_s);
    msg->header.frame_id = frame_id;
    msg->header.seq = seq++;
    try {
      bag->write(topic, ToRosTime(receive_s < 0.0 ? stamp_s : receive_s), *msg);
    } catch (const std::exception& e) {
      Abandon();
      return Status::Error("cannot write " + topic + " to " + path + ": " + e.what() +
                           " (disk full?); the partial bag was removed");
    }
    return Status::Ok();
  }
};

BagWriter::BagWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

BagWriter::~BagWriter() {
  if (impl_ && impl_->open) {
    try {
      impl_->bag->close();
      std::remove(impl_->temp_path.c_str());
    } catch (...) {
      impl_->Abandon();
    }
  }
}

StatusOr<std::unique_ptr<BagWriter>> BagWriter::Create(const std::string& path,
                                                       BagCompression compression) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->temp_path = path + ".tmp." + std::to_string(getpid());
  try {
    impl->bag->open(impl->temp_path, rosbag::bagmode::Write);
    switch (compression) {
      case BagCompression::kNone:
        impl->bag->setCompression(rosbag::compression::Uncompressed);
        break;
      case BagCompression::kBz2:
        impl->bag->setCompression(rosbag::compression::BZ2);
        break;
      case BagCompression::kLz4:
        impl->bag->setCompression(rosbag::compression::LZ4);
        break;
    }
  } catch (const std::exception& e) {
    impl->Abandon();
    return Status::Error("cannot create bag " + path + ": " + e.what() +
                         " (does the directory exist, is it writable, is the disk full?)");
  }
  impl->open = true;
  return std::unique_ptr<BagWriter>(new BagWriter(std::move(impl)));
}

Status BagWriter::WriteImu(const std::string& topic, const ImuSample& sample,
                           const std::string& frame_id, double receive_s) {
  sensor_msgs::Imu msg;
  msg.orientation_covariance[0] = -1.0;  // no orientation estimate
  msg.linear_acceleration.x = sample.accel_mps2.x();
  msg.linear_acceleration.y = sample.accel_mps2.y();
  msg.linear_acceleration.z = sample.accel_mps2.z();
  msg.angular_velocity.x = sample.gyro_radps.x();
  msg.angular_velocity.y = sample.gyro_radps.y();
  msg.angular_velocity.z = sample.gyro_radps.z();
  return impl_->Write(topic, sample.t_s, receive_s, &msg, frame_id);
}

Status BagWriter::WriteOdometry(const std::string& topic, const SpeedSample& sample,
                                const std::string& frame_id, double receive_s) {
  nav_msgs::Odometry msg;
  msg.child_frame_id = "base_link";
  msg.pose.pose.orientation.w = 1.0;
  msg.twist.twist.linear.x = sample.speed_mps;
  msg.twist.twist.angular.z = sample.yaw_rate_radps;
  return impl_->Write(topic, sample.t_s, receive_s, &msg, frame_id);
}

Status BagWriter::WriteTwistStamped(const std::string& topic, const SpeedSample& sample,
                                    const std::string& frame_id, double receive_s) {
  geometry_msgs::TwistStamped msg;
  msg.twist.linear.x = sample.speed_mps;
  msg.twist.angular.z = sample.yaw_rate_radps;
  return impl_->Write(topic, sample.t_s, receive_s, &msg, frame_id);
}

Status BagWriter::WriteImage(const std::string& topic, double stamp_s, const cv::Mat& image,
                             const std::string& encoding, const std::string& frame_id,
                             double receive_s) {
  int expected_type = -1;
  if (encoding == "rgb8" || encoding == "bgr8") expected_type = CV_8UC3;
  if (encoding == "rgba8" || encoding == "bgra8") expected_type = CV_8UC4;
  if (encoding == "mono8" || encoding.rfind("bayer_", 0) == 0) expected_type = CV_8UC1;
  if (encoding == "32FC1") expected_type = CV_32FC1;
  if (encoding == "16UC1" || encoding == "mono16") expected_type = CV_16UC1;
  if (expected_type < 0) {
    return Status::Error(topic + ": cannot write encoding '" + encoding +
                         "' (rgb8, bgr8, rgba8, bgra8, mono8, bayer_*8, 32FC1, 16UC1, mono16)");
  }
  if (image.type() != expected_type || image.empty()) {
    return Status::Error(topic + ": image type does not match encoding " + encoding);
  }
  sensor_msgs::Image msg;
  msg.height = static_cast<uint32_t>(image.rows);
  msg.width = static_cast<uint32_t>(image.cols);
  msg.encoding = encoding;
  msg.is_bigendian = 0;
  const size_t row_bytes = image.cols * image.elemSize();
  msg.step = static_cast<uint32_t>(row_bytes);
  msg.data.resize(row_bytes * image.rows);
  for (int r = 0; r < image.rows; ++r) {
    std::memcpy(msg.data.data() + r * row_bytes, image.ptr(r), row_bytes);
  }
  return impl_->Write(topic, stamp_s, receive_s, &msg, frame_id);
}

Status BagWriter::WriteCompressedImage(const std::string& topic, double stamp_s, const cv::Mat& rgb,
                                       const std::string& format, const std::string& frame_id,
                                       double receive_s) {
  if (format != "jpeg" && format != "png") {
    return Status::Error(topic + ": compressed format must be jpeg or png, not " + format);
  }
  cv::Mat bgr;
  if (rgb.channels() == 3) {
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  } else {
    bgr = rgb;
  }
  std::vector<uint8_t> bytes;
  ROUGHLABEL_ASSIGN_OR_RETURN(
      const bool encoded, internal::ImEncode(format == "jpeg" ? ".jpg" : ".png", bgr, {}, &bytes));
  if (!encoded) {
    return Status::Error(topic + ": could not encode the image as " + format);
  }
  sensor_msgs::CompressedImage msg;
  msg.format = (rgb.channels() == 3 ? "rgb8; " : "mono8; ") + format + " compressed " +
               (rgb.channels() == 3 ? "bgr8" : "mono8");
  msg.data = std::move(bytes);
  return impl_->Write(topic, stamp_s, receive_s, &msg, frame_id);
}

Status BagWriter::WriteCompressedDepth(const std::string& topic, double stamp_s,
                                       const cv::Mat& depth_m, const std::string& encoding,
                                       double depth_max_m, const std::string& frame_id,
                                       double receive_s) {
  if (depth_m.empty() || depth_m.type() != CV_32FC1) {
    return Status::Error(topic + ": compressedDepth needs a CV_32FC1 depth image");
  }
  if (encoding != "16UC1" && encoding != "32FC1") {
    return Status::Error(topic + ": compressedDepth encoding must be 16UC1 or 32FC1");
  }
  if (!(depth_max_m > 0.0)) return Status::Error(topic + ": depth_max_m must be > 0");
  constexpr float kQuantisation = 100.0f;  // compressed_depth_image_transport's default
  const float a = kQuantisation * (kQuantisation + 1.0f);
  const float b = 1.0f - a / static_cast<float>(depth_max_m);
  cv::Mat v(depth_m.rows, depth_m.cols, CV_16UC1);
  for (int r = 0; r < depth_m.rows; ++r) {
    const float* z = depth_m.ptr<float>(r);
    uint16_t* out = v.ptr<uint16_t>(r);
    for (int c = 0; c < depth_m.cols; ++c) {
      const float zc = z[c];
      if (!(zc > 0.0f) || !std::isfinite(zc)) {
        out[c] = 0;
      } else if (encoding == "16UC1") {
        const long mm = std::lround(zc * 1000.0);
        out[c] = mm >= 1 && mm <= 65535 ? static_cast<uint16_t>(mm) : 0;
      } else {
        const float q = zc < depth_max_m ? a / zc + b : 0.0f;
        out[c] = q >= 1.0f && q <= 65535.0f ? static_cast<uint16_t>(q) : 0;
      }
    }
  }
  std::vector<uint8_t> png;
  ROUGHLABEL_ASSIGN_OR_RETURN(const bool encoded, internal::ImEncode(".png", v, {}, &png));
  if (!encoded) return Status::Error(topic + ": could not encode the depth as PNG");
  sensor_msgs::CompressedImage msg;
  msg.format = encoding + "; compressedDepth png";
  msg.data.resize(12);
  const int32_t inverse_depth = 0;  // compressed_depth_image_transport's INV_DEPTH
  const float params[2] = {encoding == "32FC1" ? a : 0.0f, encoding == "32FC1" ? b : 0.0f};
  std::memcpy(msg.data.data(), &inverse_depth, 4);
  std::memcpy(msg.data.data() + 4, params, 8);
  msg.data.insert(msg.data.end(), png.begin(), png.end());
  return impl_->Write(topic, stamp_s, receive_s, &msg, frame_id);
}

Status BagWriter::WriteCameraInfo(const std::string& topic, double stamp_s, int width, int height,
                                  const Eigen::Matrix3d& K, const Eigen::Matrix<double, 3, 4>& P,
                                  const std::string& frame_id, double receive_s,
                                  const std::string& distortion_model,
                                  const std::vector<double>& D) {
  sensor_msgs::CameraInfo msg;
  msg.width = static_cast<uint32_t>(width);
  msg.height = static_cast<uint32_t>(height);
  msg.distortion_model = distortion_model;
  msg.D = D;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      msg.K[r * 3 + c] = K(r, c);
      msg.R[r * 3 + c] = r == c ? 1.0 : 0.0;
    }
    for (int c = 0; c < 4; ++c) msg.P[r * 4 + c] = P(r, c);
  }
  return impl_->Write(topic, stamp_s, receive_s, &msg, frame_id);
}

Status BagWriter::Close() {
  if (!impl_->open) return Status::Error("bag " + impl_->path + " is already closed");
  try {
    impl_->bag->close();
  } catch (const std::exception& e) {
    impl_->Abandon();
    return Status::Error("cannot finish bag " + impl_->path + ": " + e.what() +
                         " (disk full?); the partial bag was removed");
  }
  impl_->open = false;
  if (std::rename(impl_->temp_path.c_str(), impl_->path.c_str()) != 0) {
    const int error = errno;
    std::remove(impl_->temp_path.c_str());
    return Status::Error("cannot rename the finished bag to " + impl_->path + ": " +
                         std::strerror(error));
  }
  return Status::Ok();
}

}  // namespace roughlabel::io
