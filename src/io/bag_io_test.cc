// Round trips through rosbag_storage: what BagWriter writes, BagReader reads back exactly.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ros_messages.h"
#include "roughlabel/io/bag_reader.h"
#include "roughlabel/io/bag_writer.h"

namespace roughlabel::io {
namespace {
namespace fs = std::filesystem;

std::string TempPath(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("roughlabel_io_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

cv::Mat Gradient(int rows, int cols) {
  cv::Mat rgb(rows, cols, CV_8UC3);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c)
      rgb.at<cv::Vec3b>(r, c) = cv::Vec3b(r * 7 % 256, c * 5 % 256, 100);
  }
  return rgb;
}

class BagRoundTrip : public ::testing::TestWithParam<BagCompression> {};

TEST_P(BagRoundTrip, EveryMessageTypeComesBackInStampOrder) {
  const std::string path = TempPath("round_trip_" + std::to_string(int(GetParam())) + ".bag");
  {
    auto writer = BagWriter::Create(path, GetParam());
    ASSERT_TRUE(writer.ok()) << writer.status().message();
    // IMU written out of order: stamps 1.00, 1.02, 1.01 and a duplicate 1.02.
    double receive_s = 1.0;  // arrival order = writing order
    for (double t : {1.00, 1.02, 1.01, 1.02}) {
      receive_s += 0.01;
      ImuSample s;
      s.t_s = t;
      s.accel_mps2 = {0.1, -0.2, 9.8 + t};
      s.gyro_radps = {0.0, 0.0, t};
      ASSERT_TRUE((*writer)->WriteImu("/imu", s, "imu", receive_s).ok());
    }
    for (int i = 0; i < 3; ++i) {
      SpeedSample v;
      v.t_s = 1.0 + 0.02 * i;
      v.speed_mps = 2.0 + i;
      v.yaw_rate_radps = 0.1 * i;
      ASSERT_TRUE((*writer)->WriteOdometry("/odom", v).ok());
      ASSERT_TRUE((*writer)->WriteTwistStamped("/twist", v).ok());
    }
    Eigen::Matrix3d K;
    K << 100, 0, 15.5, 0, 110, 11.5, 0, 0, 1;
    Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();
    P.leftCols<3>() = K;
    ASSERT_TRUE((*writer)->WriteCameraInfo("/info", 1.0, 32, 24, K, P).ok());
    const cv::Mat rgb = Gradient(24, 32);
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    cv::Mat depth(24, 32, CV_32FC1, cv::Scalar(2.5f));
    depth.at<float>(0, 0) = 0.0f;  // invalid
    cv::Mat depth_mm(24, 32, CV_16UC1, cv::Scalar(2500));
    depth_mm.at<uint16_t>(1, 1) = 0;
    // Images: frame 1.1 is written before 1.0 (reordered), bgr8 must come back as RGB.
    ASSERT_TRUE((*writer)->WriteImage("/rgb", 1.1, bgr, "bgr8", "camera", 1.2).ok());
    ASSERT_TRUE((*writer)->WriteImage("/rgb", 1.0, rgb, "rgb8", "camera", 1.3).ok());
    ASSERT_TRUE((*writer)->WriteImage("/depth", 1.0, depth, "32FC1").ok());
    ASSERT_TRUE((*writer)->WriteImage("/depth", 1.1, depth_mm, "16UC1").ok());
    ASSERT_TRUE((*writer)->WriteCompressedImage("/png", 2.0, rgb, "png").ok());
    ASSERT_TRUE((*writer)->Close().ok());
  }
  ASSERT_FALSE(fs::exists(path + ".tmp." + std::to_string(getpid())));
  auto reader = BagReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.status().message();

  StampStats imu_stats;
  auto imu = (*reader)->ReadImu("/imu", &imu_stats);
  ASSERT_TRUE(imu.ok()) << imu.status().message();
  ASSERT_EQ(imu->size(), 4u);
  EXPECT_DOUBLE_EQ((*imu)[0].t_s, 1.00);
  EXPECT_DOUBLE_EQ((*imu)[1].t_s, 1.01);
  EXPECT_DOUBLE_EQ((*imu)[3].t_s, 1.02);
  EXPECT_DOUBLE_EQ((*imu)[1].accel_mps2.z(), 9.8 + 1.01);
  EXPECT_EQ(imu_stats.out_of_order, 1);
  EXPECT_EQ(imu_stats.duplicates, 0);  // counted between neighbours in arrival order
  EXPECT_EQ(imu_stats.count, 4);

  for (const char* topic : {"/odom", "/twist"}) {
    auto speed = (*reader)->ReadSpeed(topic);
    ASSERT_TRUE(speed.ok()) << speed.status().message();
    ASSERT_EQ(speed->size(), 3u);
    EXPECT_DOUBLE_EQ((*speed)[2].speed_mps, 4.0);
    EXPECT_DOUBLE_EQ((*speed)[2].yaw_rate_radps, 0.2);
  }

  auto info = (*reader)->ReadCameraInfo("/info");
  ASSERT_TRUE(info.ok() && info->has_value());
  EXPECT_EQ((*info)->width, 32);
  EXPECT_DOUBLE_EQ((*info)->P(1, 2), 11.5);

  std::vector<int> indices;
  std::vector<double> stamps;
  int paired = 0;
  const Status visited = (*reader)->ForEachFrame(
      "/rgb", "/depth", [&](const ImageFrame& image, const ImageFrame* depth) {
        indices.push_back(image.index);
        stamps.push_back(image.stamp_s);
        EXPECT_EQ(image.image.type(), CV_8UC3);
        const cv::Mat expected = Gradient(24, 32);
        EXPECT_EQ(cv::norm(image.image, expected, cv::NORM_INF), 0.0) << image.encoding;
        if (depth) {
          ++paired;
          EXPECT_NEAR(depth->stamp_s, image.stamp_s, 1e-9);
          EXPECT_EQ(depth->image.type(), CV_32FC1);
          EXPECT_FLOAT_EQ(depth->image.at<float>(5, 5), 2.5f);
          EXPECT_TRUE(std::isnan(
              depth->image.at<float>(image.index == 0 ? 0 : 1, image.index == 0 ? 0 : 1)));
        }
        return Status::Ok();
      });
  ASSERT_TRUE(visited.ok()) << visited.message();
  EXPECT_EQ(indices, (std::vector<int>{0, 1}));
  EXPECT_EQ(stamps, (std::vector<double>{1.0, 1.1}));
  EXPECT_EQ(paired, 2);

  int compressed = 0;
  ASSERT_TRUE((*reader)
                  ->ForEachFrame("/png", "",
                                 [&](const ImageFrame& image, const ImageFrame*) {
                                   ++compressed;
                                   EXPECT_EQ(cv::norm(image.image, Gradient(24, 32), cv::NORM_INF),
                                             0.0);
                                   return Status::Ok();
                                 })
                  .ok());
  EXPECT_EQ(compressed, 1);

  auto summary = (*reader)->Summarize();
  ASSERT_TRUE(summary.ok()) << summary.status().message();
  const std::string expected_compression = GetParam() == BagCompression::kNone  ? "none"
                                           : GetParam() == BagCompression::kBz2 ? "bz2"
                                                                                : "lz4";
  EXPECT_EQ(summary->compression, expected_compression);
  ASSERT_EQ(summary->topics.size(), 7u);
  const TopicSummary& imu_summary = summary->topics[1];  // sorted: /depth, /imu, ...
  EXPECT_EQ(imu_summary.name, "/imu");
  EXPECT_EQ(imu_summary.count, 4);
  EXPECT_EQ(imu_summary.stamps.out_of_order, 1);
  EXPECT_NEAR(imu_summary.rate_hz, 3 / 0.02, 1e-6);
  EXPECT_NEAR(imu_summary.largest_gap_s, 0.01, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Compression, BagRoundTrip,
                         ::testing::Values(BagCompression::kNone, BagCompression::kBz2,
                                           BagCompression::kLz4));

TEST(BagReader, MissingFileNamesIt) {
  auto reader = BagReader::Open("/nonexistent/x.bag");
  ASSERT_FALSE(reader.ok());
  EXPECT_NE(reader.status().message().find("/nonexistent/x.bag"), std::string::npos);
}

TEST(BagReader, TruncatedAndCorruptBagsAreErrors) {
  const std::string good = TempPath("good.bag");
  {
    auto writer = BagWriter::Create(good);
    ASSERT_TRUE(writer.ok());
    for (int i = 0; i < 200; ++i) {
      ImuSample s;
      s.t_s = 1.0 + i * 0.01;
      ASSERT_TRUE((*writer)->WriteImu("/imu", s).ok());
    }
    ASSERT_TRUE((*writer)->Close().ok());
  }
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string truncated = TempPath("truncated.bag");
  std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  auto t = BagReader::Open(truncated);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("truncated"), std::string::npos) << t.status().message();

  const std::string garbage = TempPath("garbage.bag");
  std::ofstream(garbage, std::ios::binary) << "this is not a bag at all";
  EXPECT_FALSE(BagReader::Open(garbage).ok());
}

TEST(BagReader, AHeaderFieldOverrunningItsRecordIsRefusedBeforeRosbagReadsIt) {
  const std::string good = TempPath("fields.bag");
  {
    auto writer = BagWriter::Create(good);
    ASSERT_TRUE(writer.ok());
    ImuSample s;
    s.t_s = 1.0;
    ASSERT_TRUE((*writer)->WriteImu("/imu", s).ok());
    ASSERT_TRUE((*writer)->Close().ok());
  }
  ASSERT_TRUE(BagReader::Open(good).ok());
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Byte 13: the file header record's length; byte 17: its first field's length.
  bytes[19] = '\x7f';  // the field now claims ~8 MB inside a header of a few dozen bytes
  const std::string bad = TempPath("field_overrun.bag");
  std::ofstream(bad, std::ios::binary) << bytes;
  auto r = BagReader::Open(bad);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("the record at byte 13 has a header field past its end"),
            std::string::npos)
      << r.status().message();
}

TEST(BagReader, AbsentTopicAndWrongTypeNameWhatIsThere) {
  const std::string path = TempPath("topics.bag");
  {
    auto writer = BagWriter::Create(path);
    ASSERT_TRUE(writer.ok());
    ImuSample s;
    s.t_s = 1.0;
    ASSERT_TRUE((*writer)->WriteImu("/imu/data", s).ok());
    ASSERT_TRUE((*writer)->Close().ok());
  }
  auto reader = BagReader::Open(path);
  ASSERT_TRUE(reader.ok());
  auto absent = (*reader)->ReadSpeed("/odom");
  ASSERT_FALSE(absent.ok());
  EXPECT_NE(absent.status().message().find("/imu/data (sensor_msgs/Imu)"), std::string::npos)
      << absent.status().message();
  auto wrong = (*reader)->ReadSpeed("/imu/data");
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.status().message().find("has type sensor_msgs/Imu"), std::string::npos);
}

TEST(DecodeImage, UnknownEncodingAndTruncatedDataAreErrors) {
  sensor_msgs::Image msg;
  msg.width = 4;
  msg.height = 2;
  msg.encoding = "yuv422";
  msg.step = 8;
  msg.data.assign(16, 0);
  auto unknown = internal::DecodeImage(msg, "/cam");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("unsupported camera image encoding 'yuv422'"),
            std::string::npos);
  msg.encoding = "rgb8";
  msg.step = 12;
  msg.data.assign(20, 0);  // needs 24
  auto truncated = internal::DecodeImage(msg, "/cam");
  ASSERT_FALSE(truncated.ok());
  EXPECT_NE(truncated.status().message().find("truncated"), std::string::npos);
  msg.data.assign(24, 7);
  EXPECT_TRUE(internal::DecodeImage(msg, "/cam").ok());
}

TEST(DecodeImage, DepthConventions) {
  sensor_msgs::Image msg;
  msg.width = 2;
  msg.height = 1;
  msg.encoding = "16UC1";
  msg.step = 4;
  msg.data = {0xE8, 0x03, 0x00, 0x00};  // 1000 mm, 0 (invalid)
  auto depth = internal::DecodeImage(msg, "/depth");
  ASSERT_TRUE(depth.ok());
  EXPECT_FLOAT_EQ(depth->at<float>(0, 0), 1.0f);
  EXPECT_TRUE(std::isnan(depth->at<float>(0, 1)));
}

long PeakRssKb() {
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

// 120 VGA frames (~110 MB of pixels) stream through ForEachFrame while the process's peak
// memory grows by far less than the bag: frames are decoded one window at a time.
TEST(BagReader, StreamsImagesInBoundedMemory) {
#if defined(__SANITIZE_ADDRESS__)
  // ASan keeps freed blocks in its quarantine (256 MB), so peak RSS measures ASan, not us.
  GTEST_SKIP() << "peak memory is measured in the Release build";
#endif
  const std::string path = TempPath("big.bag");
  constexpr int kFrames = 120;
  {
    auto writer = BagWriter::Create(path);
    ASSERT_TRUE(writer.ok());
    cv::Mat rgb(480, 640, CV_8UC3);
    for (int k = 0; k < kFrames; ++k) {
      rgb.setTo(cv::Scalar(k, 255 - k, 7));
      ASSERT_TRUE((*writer)->WriteImage("/rgb", 1.0 + 0.1 * k, rgb, "rgb8").ok());
    }
    ASSERT_TRUE((*writer)->Close().ok());
  }
  const long bag_kb = static_cast<long>(fs::file_size(path) / 1024);
  const long before_kb = PeakRssKb();
  auto reader = BagReader::Open(path);
  ASSERT_TRUE(reader.ok());
  int frames = 0;
  ASSERT_TRUE((*reader)
                  ->ForEachFrame("/rgb", "",
                                 [&](const ImageFrame& f, const ImageFrame*) {
                                   EXPECT_EQ(f.image.at<cv::Vec3b>(0, 0)[0], frames % 256);
                                   ++frames;
                                   return Status::Ok();
                                 })
                  .ok());
  EXPECT_EQ(frames, kFrames);
  const long grown_kb = PeakRssKb() - before_kb;
  EXPECT_LT(grown_kb, bag_kb / 3) << "peak memory grew by " << grown_kb << " kB for a " << bag_kb
                                  << " kB bag";
  fs::remove(path);
}

}  // namespace
}  // namespace roughlabel::io

namespace roughlabel::io {
namespace {

// Writes images until something fails; the status of the first failure (Create included).
Status WriteUntilFull(const std::string& path, bool close_explicitly) {
  auto writer = BagWriter::Create(path);
  if (!writer.ok()) return writer.status();
  const cv::Mat image(400, 400, CV_8UC3, cv::Scalar(1, 2, 3));
  Status status = Status::Ok();
  for (int i = 0; i < 20 && status.ok(); ++i) {
    status = (*writer)->WriteImage("/image", 10.0 + i, image, "rgb8");
  }
  if (status.ok() && close_explicitly) status = (*writer)->Close();
  writer->reset();  // the destructor must not throw either (it used to abort)
  return status;
}

// A full disk, two ways: the temporary bag is /dev/full (fails on the header), or a file-size
// limit of 1 MB (fails in the middle of the bag, then on close). Before, rosbag::Bag's
// destructor closed again, threw and aborted.
TEST(BagWriter, FullDiskIsAnErrorAndLeavesNoBag) {
  const std::string path = TempPath("full.bag");
  const std::string temp = path + ".tmp." + std::to_string(getpid());
  fs::remove(temp);
  fs::create_symlink("/dev/full", temp);
  Status status = WriteUntilFull(path, true);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("disk full?"), std::string::npos) << status.message();
  EXPECT_FALSE(fs::exists(fs::symlink_status(temp)));
  EXPECT_FALSE(fs::exists(path));

  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit small = old;
  small.rlim_cur = 1 << 20;
  auto* previous = std::signal(SIGXFSZ, SIG_IGN);  // EFBIG instead of the signal
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  for (const bool close_explicitly : {true, false}) {
    status = WriteUntilFull(path, close_explicitly);
    if (close_explicitly) {
      EXPECT_FALSE(status.ok());
      EXPECT_NE(status.message().find("disk full?"), std::string::npos) << status.message();
      EXPECT_NE(status.message().find(path), std::string::npos) << status.message();
    }
    EXPECT_FALSE(fs::exists(temp));
    EXPECT_FALSE(fs::exists(path));
  }
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, previous);
}

sensor_msgs::Image RawImage(const std::string& encoding, int width, int height,
                            const std::vector<uint8_t>& data) {
  sensor_msgs::Image msg;
  msg.encoding = encoding;
  msg.width = width;
  msg.height = height;
  msg.step = static_cast<uint32_t>(data.size() / height);
  msg.data = data;
  return msg;
}

TEST(DecodeImage, FourChannelAndMono16) {
  // rgba8 / bgra8: two pixels, alpha dropped.
  const std::vector<uint8_t> bytes = {10, 20, 30, 255, 40, 50, 60, 0};
  auto rgba = internal::DecodeImage(RawImage("rgba8", 2, 1, bytes), "/cam");
  ASSERT_TRUE(rgba.ok()) << rgba.status().message();
  EXPECT_EQ(rgba->type(), CV_8UC3);
  EXPECT_EQ(rgba->at<cv::Vec3b>(0, 1), cv::Vec3b(40, 50, 60));
  auto bgra = internal::DecodeImage(RawImage("bgra8", 2, 1, bytes), "/cam");
  ASSERT_TRUE(bgra.ok());
  EXPECT_EQ(bgra->at<cv::Vec3b>(0, 0), cv::Vec3b(30, 20, 10));
  // mono16 0x1234 = 4660: a camera image keeps the high byte (4660 / 256 = 18.2 -> 18), depth
  // reads millimetres (4.66 m).
  const std::vector<uint8_t> mono16 = {0x34, 0x12};  // little-endian
  auto grey = internal::DecodeImage(RawImage("mono16", 1, 1, mono16), "/cam");
  ASSERT_TRUE(grey.ok());
  EXPECT_EQ(grey->type(), CV_8UC1);
  EXPECT_EQ(grey->at<uint8_t>(0, 0), 18);
  auto depth =
      internal::DecodeImage(RawImage("mono16", 1, 1, mono16), "/d", internal::ImageRole::kDepth);
  ASSERT_TRUE(depth.ok());
  EXPECT_FLOAT_EQ(depth->at<float>(0, 0), 4.66f);
  // A colour encoding on the depth topic is refused, naming what is supported.
  auto wrong =
      internal::DecodeImage(RawImage("rgba8", 2, 1, bytes), "/d", internal::ImageRole::kDepth);
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.status().message().find("unsupported depth image encoding 'rgba8'"),
            std::string::npos);
}

TEST(DecodeImage, BayerPatternsGiveTheFilteredColours) {
  // A uniform colour (200, 100, 50) seen through each filter pattern: every demosaiced pixel
  // is that colour again (interpolating equal neighbours).
  const cv::Vec3b colour(200, 100, 50);
  for (const std::string pattern : {"rggb", "bggr", "gbrg", "grbg"}) {
    std::vector<uint8_t> mosaic(8 * 8);
    for (int r = 0; r < 8; ++r) {
      for (int c = 0; c < 8; ++c) {
        const char f = pattern[2 * (r % 2) + c % 2];
        mosaic[r * 8 + c] = colour[f == 'r' ? 0 : f == 'g' ? 1 : 2];
      }
    }
    auto rgb = internal::DecodeImage(RawImage("bayer_" + pattern + "8", 8, 8, mosaic), "/cam");
    ASSERT_TRUE(rgb.ok()) << rgb.status().message();
    ASSERT_EQ(rgb->type(), CV_8UC3);
    for (int r = 1; r < 7; ++r) {
      for (int c = 1; c < 7; ++c) EXPECT_EQ(rgb->at<cv::Vec3b>(r, c), colour) << pattern;
    }
  }
}

TEST(BagIo, CompressedDepthRoundTrip) {
  const std::string path = TempPath("compressed_depth.bag");
  cv::Mat depth(6, 8, CV_32FC1, cv::Scalar(2.0f));
  depth.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  depth.at<float>(1, 1) = 1.5f;
  depth.at<float>(2, 2) = 45.0f;  // beyond depth_max (40 m) for 32FC1
  {
    auto writer = BagWriter::Create(path);
    ASSERT_TRUE(writer.ok()) << writer.status().message();
    ASSERT_TRUE((*writer)
                    ->WriteImage("/rgb", 1.0, cv::Mat(6, 8, CV_8UC3, cv::Scalar(1, 2, 3)), "rgb8")
                    .ok());
    ASSERT_TRUE((*writer)
                    ->WriteImage("/rgb", 2.0, cv::Mat(6, 8, CV_8UC3, cv::Scalar(1, 2, 3)), "rgb8")
                    .ok());
    ASSERT_TRUE((*writer)->WriteCompressedDepth("/depth", 1.0, depth, "16UC1", 40.0).ok());
    ASSERT_TRUE((*writer)->WriteCompressedDepth("/depth", 2.0, depth, "32FC1", 40.0).ok());
    ASSERT_TRUE((*writer)->Close().ok());
  }
  auto reader = BagReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.status().message();
  int seen = 0;
  const Status visited =
      (*reader)->ForEachFrame("/rgb", "/depth", [&](const ImageFrame& image, const ImageFrame* d) {
        EXPECT_NE(d, nullptr);
        if (d == nullptr) return Status::Ok();
        ++seen;
        EXPECT_EQ(d->encoding, "compressedDepth");
        const cv::Mat& z = d->image;
        EXPECT_TRUE(std::isnan(z.at<float>(0, 0)));
        if (image.index == 0) {  // millimetres: exact
          EXPECT_FLOAT_EQ(z.at<float>(1, 1), 1.5f);
          EXPECT_FLOAT_EQ(z.at<float>(3, 3), 2.0f);
          EXPECT_FLOAT_EQ(z.at<float>(2, 2), 45.0f);
        } else {
          // Inverse depth v = A / z + B truncated to an integer, A = 100 * 101: the error is at
          // most one step, dz = z^2 / A (4e-4 m at 2 m).
          EXPECT_NEAR(z.at<float>(3, 3), 2.0f, 2.0 * 2.0 / 10100.0);
          EXPECT_NEAR(z.at<float>(1, 1), 1.5f, 1.5 * 1.5 / 10100.0);
          EXPECT_TRUE(std::isnan(z.at<float>(2, 2)));  // beyond depth_max
        }
        return Status::Ok();
      });
  ASSERT_TRUE(visited.ok()) << visited.message();
  EXPECT_EQ(seen, 2);
  // On the camera topic a compressedDepth message is refused with a reason.
  const Status as_image = (*reader)->ForEachFrame(
      "/depth", "", [](const ImageFrame&, const ImageFrame*) { return Status::Ok(); });
  ASSERT_FALSE(as_image.ok());
  EXPECT_NE(as_image.message().find("compressedDepth message on the camera image topic"),
            std::string::npos)
      << as_image.message();
}

}  // namespace
}  // namespace roughlabel::io
