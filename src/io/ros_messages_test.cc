// Hostile ROS message bytes: array lengths, image sizes and CameraInfo values are checked.
#include "ros_messages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "image_header.h"
#include "ros_deserialize.h"

namespace roughlabel::io::internal {
namespace {

template <typename M>
std::vector<uint8_t> Serialize(const M& msg) {
  std::vector<uint8_t> bytes(ros::serialization::serializationLength(msg));
  ros::serialization::OStream out(bytes.data(), static_cast<uint32_t>(bytes.size()));
  ros::serialization::serialize(out, msg);
  return bytes;
}

// A PNG signature and IHDR declaring `width` x `height`, then garbage instead of pixel data.
std::vector<uint8_t> PngHeader(uint32_t width, uint32_t height) {
  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n',
                              0,    0,   0,   13,  'I',  'H',  'D',  'R'};
  for (uint32_t v : {width, height}) {
    for (int shift = 24; shift >= 0; shift -= 8) png.push_back(static_cast<uint8_t>(v >> shift));
  }
  png.insert(png.end(), {8, 2, 0, 0, 0, 0, 0, 0, 0});
  png.resize(4096, 0x55);
  return png;
}

TEST(DeserializeMessage, RefusesAnArrayLongerThanTheBytes) {
  sensor_msgs::Image msg;
  msg.encoding = "mono8";
  std::vector<uint8_t> bytes = Serialize(msg);
  // The last four bytes are data's length (empty): claim 4 billion bytes.
  const uint32_t huge = 0xFFFFFFF0u;
  std::memcpy(bytes.data() + bytes.size() - 4, &huge, 4);
  sensor_msgs::Image back;
  const Status s = DeserializeMessage(bytes.data(), bytes.size(), &back, "/cam");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("an array claims 4294967280 elements"), std::string::npos)
      << s.message();
  EXPECT_EQ(back.data.capacity(), 0u);  // nothing was allocated
}

TEST(DeserializeMessage, ReadsAWholeMessageAndRefusesATruncatedOne) {
  sensor_msgs::Imu msg;
  msg.linear_acceleration.z = 9.81;
  const std::vector<uint8_t> bytes = Serialize(msg);
  sensor_msgs::Imu back;
  ASSERT_TRUE(DeserializeMessage(bytes.data(), bytes.size(), &back, "/imu").ok());
  EXPECT_EQ(ImuFromMessage(back).accel_mps2.z(), 9.81);
  EXPECT_FALSE(DeserializeMessage(bytes.data(), bytes.size() - 1, &back, "/imu").ok());
}

TEST(DecodeCompressedImage, RefusesADecompressionBombBeforeDecoding) {
  sensor_msgs::CompressedImage msg;
  msg.format = "png";
  msg.data = PngHeader(16000, 16000);
  const auto bomb = DecodeCompressedImage(msg, "/cam/compressed");
  ASSERT_FALSE(bomb.ok());
  EXPECT_NE(bomb.status().message().find("declares 16000x16000 = 256000000 pixels"),
            std::string::npos)
      << bomb.status().message();
  msg.data = {'G', 'I', 'F', '8', '9', 'a', 1, 0, 1, 0};
  const auto gif = DecodeCompressedImage(msg, "/cam/compressed");
  ASSERT_FALSE(gif.ok());
  EXPECT_NE(gif.status().message().find("not a PNG, JPEG or TIFF"), std::string::npos);
}

TEST(ImageHeader, ReadsPngJpegAndTiffSizes) {
  const std::vector<uint8_t> png = PngHeader(640, 480);
  auto p = ReadDeclaredImageSize(png.data(), png.size(), "a.png");
  ASSERT_TRUE(p.ok()) << p.status().message();
  EXPECT_EQ(p->width, 640);
  EXPECT_EQ(p->height, 480);
  // SOI, an APP0 segment of 4 bytes, SOF0: length 11, precision 8, height 300, width 500.
  const std::vector<uint8_t> jpeg = {0xFF, 0xD8, 0xFF, 0xE0, 0,    4,    0, 0, 0xFF, 0xC0, 0,
                                     11,   8,    0x01, 0x2C, 0x01, 0xF4, 3, 1, 0x11, 0};
  auto j = ReadDeclaredImageSize(jpeg.data(), jpeg.size(), "a.jpg");
  ASSERT_TRUE(j.ok()) << j.status().message();
  EXPECT_EQ(j->width, 500);
  EXPECT_EQ(j->height, 300);
  EXPECT_FALSE(CheckEncodedImage(jpeg.data(), jpeg.size(), "png", "a.jpg").ok());
  EXPECT_FALSE(ReadDeclaredImageSize(jpeg.data(), 12, "cut.jpg").ok());
  // Little-endian TIFF, IFD at byte 8 with two LONG entries: ImageWidth, ImageLength 20000.
  std::vector<uint8_t> tiff = {'I', 'I', 42, 0, 8, 0, 0, 0, 2, 0};
  for (const auto& [tag, value] : {std::pair<uint16_t, uint32_t>{256, 20000}, {257, 20000}}) {
    const uint8_t entry[12] = {
        static_cast<uint8_t>(tag),   static_cast<uint8_t>(tag >> 8),   4, 0, 1, 0, 0, 0,
        static_cast<uint8_t>(value), static_cast<uint8_t>(value >> 8), 0, 0};
    tiff.insert(tiff.end(), entry, entry + 12);
  }
  const Status t = CheckEncodedImage(tiff.data(), tiff.size(), "png,jpeg,tiff", "big.tiff");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.message().find("declares 20000x20000"), std::string::npos) << t.message();
}

TEST(DecodeImage, DataMustBeStepTimesHeight) {
  sensor_msgs::Image msg;
  msg.width = 4;
  msg.height = 2;
  msg.encoding = "mono8";
  msg.step = 4;
  msg.data.assign(9, 0);  // one byte too many
  const auto extra = DecodeImage(msg, "/cam");
  ASSERT_FALSE(extra.ok());
  EXPECT_NE(extra.status().message().find("step x height = 4 x 2 = 8"), std::string::npos)
      << extra.status().message();
  // Found by fuzz/ros_msg_fuzz: a 32FC1 step that is not a whole number of floats made
  // cv::Mat throw out of DecodeImage.
  msg.encoding = "32FC1";
  msg.width = 1;
  msg.height = 2;
  msg.step = 5;
  msg.data.assign(10, 0);
  const auto odd_step = DecodeImage(msg, "/depth");
  ASSERT_FALSE(odd_step.ok());
  EXPECT_NE(odd_step.status().message().find("not a multiple of 4 bytes"), std::string::npos)
      << odd_step.status().message();
  msg.encoding = "mono8";
  msg.width = 20000;
  msg.height = 20000;
  msg.step = 20000;
  const auto huge = DecodeImage(msg, "/cam");
  ASSERT_FALSE(huge.ok());
  EXPECT_NE(huge.status().message().find("more than the limit"), std::string::npos);
}

TEST(CameraInfoFromMessage, KeepsTheDistortionModel) {
  sensor_msgs::CameraInfo msg;
  msg.width = 64;
  msg.height = 48;
  msg.K = {100, 0, 31.5, 0, 100, 23.5, 0, 0, 1};
  msg.distortion_model = "plumb_bob";
  msg.D = {0, 0, 0, 0, 0};
  auto rectified = CameraInfoFromMessage(msg, "/info");
  ASSERT_TRUE(rectified.ok()) << rectified.status().message();
  EXPECT_FALSE(rectified->distorted());
  msg.distortion_model = "equidistant";
  msg.D = {0, -0.01, 0, 0};
  auto fisheye = CameraInfoFromMessage(msg, "/info");
  ASSERT_TRUE(fisheye.ok());
  EXPECT_TRUE(fisheye->distorted());
  EXPECT_EQ(fisheye->distortion_model, "equidistant");
  EXPECT_EQ(fisheye->D, std::vector<double>({0, -0.01, 0, 0}));
}

TEST(CameraInfoFromMessage, RefusesNonFiniteValuesAndAbsurdSizes) {
  sensor_msgs::CameraInfo msg;
  msg.width = 640;
  msg.height = 480;
  msg.K = {500, 0, 320, 0, 500, 240, 0, 0, 1};
  msg.D = {0.1, 0, 0, 0, 0};
  ASSERT_TRUE(CameraInfoFromMessage(msg, "/info").ok());
  msg.D[2] = std::numeric_limits<double>::quiet_NaN();
  const auto nan_d = CameraInfoFromMessage(msg, "/info");
  ASSERT_FALSE(nan_d.ok());
  EXPECT_NE(nan_d.status().message().find("CameraInfo D holds a non-finite"), std::string::npos)
      << nan_d.status().message();
  msg.D[2] = 0;
  msg.K[2] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(CameraInfoFromMessage(msg, "/info").ok());
  msg.K[2] = 320;
  msg.width = 0;
  const auto zero = CameraInfoFromMessage(msg, "/info");
  ASSERT_FALSE(zero.ok());
  EXPECT_NE(zero.status().message().find("0x480 is not in [1, 100000]"), std::string::npos)
      << zero.status().message();
}

}  // namespace
}  // namespace roughlabel::io::internal
