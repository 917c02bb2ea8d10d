#include "ros_messages.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <vector>

#include "image_codecs.h"
#include "image_header.h"

namespace roughlabel::io::internal {

ros::Time ToRosTime(double seconds) {
  CHECK_GE(seconds, 0.0) << "ROS1 time cannot be negative";
  const double whole = std::floor(seconds);
  uint32_t sec = static_cast<uint32_t>(whole);
  int64_t nsec = std::llround((seconds - whole) * 1e9);
  if (nsec >= 1000000000) {
    ++sec;
    nsec -= 1000000000;
  }
  return ros::Time(sec, static_cast<uint32_t>(nsec));
}

namespace {

// Checks that the buffer holds `rows` x `cols` pixels of `elem_size` bytes (channels of
// `channel_bytes` each) with `step`.
Status CheckLayout(const sensor_msgs::Image& msg, int elem_size, int channel_bytes,
                   const std::string& where) {
  if (msg.width == 0 || msg.height == 0) {
    return Status::Error(where + ": image has zero size (" + std::to_string(msg.width) + "x" +
                         std::to_string(msg.height) + ")");
  }
  if (msg.width > kMaxImageSide || msg.height > kMaxImageSide ||
      static_cast<int64_t>(msg.width) * msg.height > kMaxImagePixels) {
    return Status::Error(where + ": image declares " + std::to_string(msg.width) + "x" +
                         std::to_string(msg.height) + " pixels, more than the limit of " +
                         std::to_string(kMaxImagePixels) + " (corrupt message?)");
  }
  const size_t row_bytes = static_cast<size_t>(msg.width) * elem_size;
  // cv::Mat needs the row step in whole channel values (4 bytes for 32FC1, 2 for 16UC1).
  if (msg.step % channel_bytes != 0) {
    return Status::Error(where + ": step " + std::to_string(msg.step) + " is not a multiple of " +
                         std::to_string(channel_bytes) + " bytes for " + msg.encoding +
                         " (corrupt message?)");
  }
  if (msg.step < row_bytes) {
    return Status::Error(where + ": step " + std::to_string(msg.step) + " is smaller than " +
                         std::to_string(row_bytes) + " bytes per row for " + msg.encoding);
  }
  const size_t needed = static_cast<size_t>(msg.step) * msg.height;
  if (msg.data.size() != needed) {
    return Status::Error(where + ": image data has " + std::to_string(msg.data.size()) +
                         " bytes, but step x height = " + std::to_string(msg.step) + " x " +
                         std::to_string(msg.height) + " = " + std::to_string(needed) +
                         " (truncated or corrupt message?)");
  }
  if (msg.is_bigendian && channel_bytes > 1) {
    return Status::Error(where + ": big-endian " + msg.encoding + " images are not supported");
  }
  return Status::Ok();
}

cv::Mat WrapMessage(const sensor_msgs::Image& msg, int type) {
  return cv::Mat(static_cast<int>(msg.height), static_cast<int>(msg.width), type,
                 const_cast<uint8_t*>(msg.data.data()), msg.step);
}

// OpenCV's Bayer names count from the second row's second pixel: ROS rggb is OpenCV's BG.
int BayerToRgbCode(const std::string& enc) {
  if (enc == "bayer_rggb8") return cv::COLOR_BayerBG2RGB;
  if (enc == "bayer_bggr8") return cv::COLOR_BayerRG2RGB;
  if (enc == "bayer_gbrg8") return cv::COLOR_BayerGR2RGB;
  if (enc == "bayer_grbg8") return cv::COLOR_BayerGB2RGB;
  return -1;
}

// Millimetres -> metres, 0 -> NaN.
cv::Mat MillimetresToMetres(const cv::Mat& mm) {
  cv::Mat out(mm.rows, mm.cols, CV_32FC1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int r = 0; r < mm.rows; ++r) {
    const uint16_t* in = mm.ptr<uint16_t>(r);
    float* row = out.ptr<float>(r);
    for (int c = 0; c < mm.cols; ++c) row[c] = in[c] == 0 ? nan : in[c] * 1e-3f;
  }
  return out;
}

constexpr char kSupported[] =
    "camera: rgb8, bgr8, rgba8, bgra8, mono8, mono16, bayer_rggb8/bggr8/gbrg8/grbg8; depth: "
    "32FC1, 16UC1, mono16";

}  // namespace

StatusOr<cv::Mat> DecodeImage(const sensor_msgs::Image& msg, const std::string& where,
                              ImageRole role) {
  const std::string& enc = msg.encoding;
  const bool depth = role == ImageRole::kDepth;
  cv::Mat out;
  if (!depth && (enc == "rgb8" || enc == "bgr8")) {
    ROUGHLABEL_RETURN_IF_ERROR(CheckLayout(msg, 3, 1, where));
    const cv::Mat view = WrapMessage(msg, CV_8UC3);
    if (enc == "rgb8") {
      out = view.clone();
    } else {
      cv::cvtColor(view, out, cv::COLOR_BGR2RGB);
    }
  } else if (!depth && (enc == "rgba8" || enc == "bgra8")) {
    ROUGHLABEL_RETURN_IF_ERROR(CheckLayout(msg, 4, 1, where));
    cv::cvtColor(WrapMessage(msg, CV_8UC4), out,
                 enc == "rgba8" ? cv::COLOR_RGBA2RGB : cv::COLOR_BGRA2RGB);
  } else if (!depth && BayerToRgbCode(enc) >= 0) {
    ROUGHLABEL_RETURN_IF_ERROR(CheckLayout(msg, 1, 1, where));
    if (msg.width < 2 || msg.height < 2) {
      return Status::Error(where + ": a Bayer image needs at least 2 x 2 pixels");
    }
    cv::cvtColor(WrapMessage(msg, CV_8UC1), out, BayerToRgbCode(enc));
  } else if (!depth && (enc == "mono8" || enc == "8UC1")) {
    ROUGHLABEL_RETURN_IF_ERROR(CheckLayout(msg, 1, 1, where));
    out = WrapMessage(msg, CV_8UC1).clone();
  } else if (!depth && enc == "mono16") {
    ROUGHLABEL_RETURN_IF_ERROR(CheckLayout(msg, 2, 2, where));
    WrapMessage(msg, CV_16UC1).convertTo(out, CV_8UC1, 1.0 / 256.0);
  } else if (enc == "32FC1") {
    ROUGHLABEL_RETURN_IF_ERROR(CheckLayout(msg, 4, 4, where));
    out = WrapMessage(msg, CV_32FC1).clone();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int r = 0; r < out.rows; ++r) {
      float* row = out.ptr<float>(r);
      for (int c = 0; c < out.cols; ++c) {
        if (!(row[c] > 0.0f) || std::isinf(row[c])) row[c] = nan;
      }
    }
  } else if (enc == "16UC1" || (depth && enc == "mono16")) {
    ROUGHLABEL_RETURN_IF_ERROR(CheckLayout(msg, 2, 2, where));
    out = MillimetresToMetres(WrapMessage(msg, CV_16UC1));
  } else {
    return Status::Error(where + ": unsupported " + (depth ? "depth" : "camera") +
                         " image encoding '" + enc + "' (supported: " + kSupported + ")");
  }
  return out;
}

ImuSample ImuFromMessage(const sensor_msgs::Imu& msg) {
  ImuSample s;
  s.t_s = ToSeconds(msg.header.stamp);
  s.accel_mps2 = {msg.linear_acceleration.x, msg.linear_acceleration.y, msg.linear_acceleration.z};
  s.gyro_radps = {msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z};
  return s;
}

SpeedSample SpeedFromOdometry(const nav_msgs::Odometry& msg) {
  SpeedSample s;
  s.t_s = ToSeconds(msg.header.stamp);
  s.speed_mps = msg.twist.twist.linear.x;
  s.yaw_rate_radps = msg.twist.twist.angular.z;
  return s;
}

StatusOr<CameraInfoData> CameraInfoFromMessage(const sensor_msgs::CameraInfo& msg,
                                               const std::string& where) {
  constexpr uint32_t kMaxSide = kMaxImageSide;
  if (msg.width == 0 || msg.height == 0 || msg.width > kMaxSide || msg.height > kMaxSide) {
    return Status::Error(where + ": CameraInfo width x height " + std::to_string(msg.width) + "x" +
                         std::to_string(msg.height) + " is not in [1, " + std::to_string(kMaxSide) +
                         "]; fix the camera driver's calibration");
  }
  auto all_finite = [](const auto& values) {
    return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
  };
  for (const auto& [name, finite] : {std::pair<const char*, bool>{"K", all_finite(msg.K)},
                                     {"P", all_finite(msg.P)},
                                     {"D", all_finite(msg.D)}}) {
    if (!finite) {
      return Status::Error(where + ": CameraInfo " + name +
                           " holds a non-finite number (NaN or inf); fix the camera driver's "
                           "calibration");
    }
  }
  CameraInfoData info;
  info.stamp_s = ToSeconds(msg.header.stamp);
  info.width = static_cast<int>(msg.width);
  info.height = static_cast<int>(msg.height);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) info.K(r, c) = msg.K[r * 3 + c];
    for (int c = 0; c < 4; ++c) info.P(r, c) = msg.P[r * 4 + c];
  }
  info.distortion_model = msg.distortion_model;
  info.D.assign(msg.D.begin(), msg.D.end());
  if (info.P(0, 0) <= 0.0) {  // some drivers leave P empty: use [K | 0]
    info.P.setZero();
    info.P.leftCols<3>() = info.K;
  }
  if (info.P(0, 0) <= 0.0 || info.P(1, 1) <= 0.0) {
    return Status::Error(where + ": CameraInfo has no valid K/P (fx, fy must be > 0)");
  }
  return info;
}

namespace {

// compressed_depth_image_transport's message: "<encoding>; compressedDepth[ png]", a 12-byte
// header (int32 format, float A, float B; little-endian) and a 16-bit PNG.
StatusOr<cv::Mat> DecodeCompressedDepth(const sensor_msgs::CompressedImage& msg,
                                        const std::string& where) {
  const std::string& format = msg.format;
  const std::string encoding = format.substr(0, format.find(';'));
  const std::string codec = format.substr(format.find("compressedDepth") + 15);
  if (codec.find("rvl") != std::string::npos) {
    return Status::Error(where +
                         ": compressedDepth rvl is not supported (only png); republish "
                         "the depth with `format: png`");
  }
  if (encoding != "16UC1" && encoding != "mono16" && encoding != "32FC1") {
    return Status::Error(where + ": compressedDepth of '" + encoding +
                         "' is not supported (16UC1 or 32FC1)");
  }
  constexpr size_t kHeaderBytes = 12;
  if (msg.data.size() <= kHeaderBytes + 8) {
    return Status::Error(where + ": compressedDepth message of " + std::to_string(msg.data.size()) +
                         " bytes holds no image (truncated?)");
  }
  float quant[2];
  std::memcpy(quant, msg.data.data() + 4, sizeof(quant));
  const uint8_t* png = msg.data.data() + kHeaderBytes;
  const size_t png_bytes = msg.data.size() - kHeaderBytes;
  if (png_bytes > static_cast<size_t>(INT32_MAX)) {
    return Status::Error(where + ": compressedDepth larger than 2 GB");
  }
  ROUGHLABEL_RETURN_IF_ERROR(
      CheckEncodedImage(png, png_bytes, "png", where + " (compressedDepth)"));
  const cv::Mat buffer(1, static_cast<int>(png_bytes), CV_8UC1, const_cast<uint8_t*>(png));
  cv::Mat v;
  try {
    ROUGHLABEL_ASSIGN_OR_RETURN(v, ImDecode(buffer, cv::IMREAD_UNCHANGED));
  } catch (const cv::Exception& e) {
    return Status::Error(where + ": could not decode the compressedDepth PNG: " + e.what());
  }
  if (v.empty() || v.type() != CV_16UC1) {
    return Status::Error(where + ": the compressedDepth PNG is not a 16-bit single-channel image");
  }
  if (encoding != "32FC1") return MillimetresToMetres(v);
  if (!std::isfinite(quant[0]) || !std::isfinite(quant[1]) || !(quant[0] > 0.0f)) {
    return Status::Error(where +
                         ": compressedDepth 32FC1 header has no valid quantisation "
                         "(A = " +
                         std::to_string(quant[0]) + ")");
  }
  cv::Mat out(v.rows, v.cols, CV_32FC1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int r = 0; r < v.rows; ++r) {
    const uint16_t* in = v.ptr<uint16_t>(r);
    float* row = out.ptr<float>(r);
    for (int c = 0; c < v.cols; ++c) {
      const float z = in[c] == 0 ? nan : quant[0] / (static_cast<float>(in[c]) - quant[1]);
      row[c] = z > 0.0f && std::isfinite(z) ? z : nan;
    }
  }
  return out;
}

}  // namespace

StatusOr<cv::Mat> DecodeCompressedImage(const sensor_msgs::CompressedImage& msg,
                                        const std::string& where, ImageRole role) {
  const std::string& format = msg.format;
  if (format.find("compressedDepth") != std::string::npos) {
    if (role != ImageRole::kDepth) {
      return Status::Error(where +
                           ": a compressedDepth message on the camera image topic; "
                           "give it as the rig's depth topic");
    }
    return DecodeCompressedDepth(msg, where);
  }
  if (role == ImageRole::kDepth) {
    return Status::Error(where + ": depth as CompressedImage must be compressedDepth (format '" +
                         format + "')");
  }
  const bool known = format.find("jpeg") != std::string::npos ||
                     format.find("jpg") != std::string::npos ||
                     format.find("png") != std::string::npos;
  if (!known) {
    return Status::Error(where + ": unsupported CompressedImage format '" + format +
                         "' (supported: jpeg, png)");
  }
  if (msg.data.empty()) return Status::Error(where + ": empty CompressedImage");
  if (msg.data.size() > static_cast<size_t>(INT32_MAX)) {
    return Status::Error(where + ": CompressedImage larger than 2 GB");
  }
  ROUGHLABEL_RETURN_IF_ERROR(CheckEncodedImage(msg.data.data(), msg.data.size(), "png,jpeg",
                                               where + " (CompressedImage)"));
  const cv::Mat buffer(1, static_cast<int>(msg.data.size()), CV_8UC1,
                       const_cast<uint8_t*>(msg.data.data()));
  cv::Mat decoded;
  try {
    ROUGHLABEL_ASSIGN_OR_RETURN(decoded, ImDecode(buffer, cv::IMREAD_UNCHANGED));
  } catch (const cv::Exception& e) {
    return Status::Error(where + ": could not decode the " + format + " data: " + e.what());
  }
  if (decoded.empty()) {
    return Status::Error(where + ": could not decode the " + format + " data (corrupt image?)");
  }
  if (decoded.depth() != CV_8U) {
    return Status::Error(where + ": compressed image is not 8 bit");
  }
  cv::Mat out;
  if (decoded.channels() == 3) {
    cv::cvtColor(decoded, out, cv::COLOR_BGR2RGB);
  } else if (decoded.channels() == 4) {
    cv::cvtColor(decoded, out, cv::COLOR_BGRA2RGB);
  } else {
    out = decoded;
  }
  return out;
}

Status CheckRecordHeaders(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return Status::Error("cannot open " + path);
  const uint64_t size = static_cast<uint64_t>(in.tellg());
  in.seekg(0);
  std::string magic(13, '\0');
  in.read(magic.data(), 13);
  if (!in || magic != "#ROSBAG V2.0\n") return Status::Ok();  // rosbag names the format
  auto damaged = [&](uint64_t at, const std::string& what) {
    return Status::Error(path + ": the record at byte " + std::to_string(at) + " " + what +
                         ": the bag is damaged (try `rosbag reindex` on a copy)");
  };
  uint64_t at = 13;
  while (at + 4 <= size) {
    uint32_t header_len = 0;
    in.seekg(static_cast<std::streamoff>(at));
    in.read(reinterpret_cast<char*>(&header_len), 4);
    if (!in) break;
    if (at + 4 + header_len + 4 > size) return damaged(at, "claims a header past the file's end");
    std::string header(header_len, '\0');
    in.read(header.data(), header_len);
    uint32_t data_len = 0;
    in.read(reinterpret_cast<char*>(&data_len), 4);
    if (!in) return damaged(at, "cannot be read");
    // Fields: [len:4]["name=value"]; rosbag's parser reads past the header if one overruns.
    for (size_t pos = 0; pos < header.size();) {
      uint32_t field_len = 0;
      if (pos + 4 > header.size()) return damaged(at, "has a header field cut short");
      std::memcpy(&field_len, header.data() + pos, 4);
      pos += 4;
      if (field_len > header.size() - pos) return damaged(at, "has a header field past its end");
      if (header.compare(pos, field_len, "") == 0 || header.find('=', pos) >= pos + field_len) {
        return damaged(at, "has a header field without '='");
      }
      pos += field_len;
    }
    const uint64_t next = at + 4 + header_len + 4 + data_len;
    if (next > size) break;  // a cut-off last record: rosbag reports the truncation
    at = next;
  }
  return Status::Ok();
}

StatusOr<std::string> ScanChunkCompression(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error("cannot open " + path);
  std::string magic(13, '\0');
  in.read(magic.data(), 13);
  if (!in || magic != "#ROSBAG V2.0\n") {
    return Status::Error(path + " is not a ROS1 bag (format 2.0)");
  }
  std::set<std::string> kinds;
  while (true) {
    uint32_t header_len = 0;
    in.read(reinterpret_cast<char*>(&header_len), 4);
    if (!in) break;
    std::string header(header_len, '\0');
    in.read(header.data(), header_len);
    uint32_t data_len = 0;
    in.read(reinterpret_cast<char*>(&data_len), 4);
    if (!in) break;
    // Header fields: [len:4]["name=value"]...
    uint8_t op = 0xff;
    std::string compression;
    size_t pos = 0;
    while (pos + 4 <= header.size()) {
      uint32_t field_len = 0;
      std::memcpy(&field_len, header.data() + pos, 4);
      pos += 4;
      if (pos + field_len > header.size()) break;
      const std::string field = header.substr(pos, field_len);
      pos += field_len;
      const size_t eq = field.find('=');
      if (eq == std::string::npos) continue;
      const std::string name = field.substr(0, eq);
      if (name == "op" && field.size() > eq + 1) op = static_cast<uint8_t>(field[eq + 1]);
      if (name == "compression") compression = field.substr(eq + 1);
    }
    if (op == 0x05) kinds.insert(compression);
    in.seekg(data_len, std::ios::cur);
  }
  if (kinds.empty()) return std::string("none");
  std::string joined;
  for (const auto& k : kinds) joined += (joined.empty() ? "" : "+") + k;
  return joined;
}

}  // namespace roughlabel::io::internal
