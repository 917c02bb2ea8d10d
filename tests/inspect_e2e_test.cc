// `roughlabel inspect` end to end, on the real Jackal bag, on a bag written by Python's
// rosbag, and on bad input.
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "roughlabel/io/bag_reader.h"
#include "tests/test_util.h"

namespace roughlabel {
namespace {
using testing_util::RunRoughlabel;
using testing_util::RunShell;

const nlohmann::json* FindTopic(const nlohmann::json& j, const std::string& name) {
  for (const auto& t : j["topics"]) {
    if (t["name"] == name) return &t;
  }
  return nullptr;
}

TEST(Inspect, RealJackalBag) {
  const auto result =
      RunRoughlabel("inspect --json " + testing_util::TestDataPath("jackal_imu_odom.bag"));
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const auto j = nlohmann::json::parse(result.stdout_text);
  const auto* imu = FindTopic(j, "/imu/data");
  const auto* odom = FindTopic(j, "/jackal_velocity_controller/odom");
  ASSERT_TRUE(imu && odom);
  EXPECT_EQ((*imu)["count"], 3061);
  EXPECT_EQ((*odom)["count"], 3060);
  EXPECT_NEAR((*imu)["rate_hz"].get<double>(), 50.0, 0.05);
  EXPECT_NEAR((*odom)["rate_hz"].get<double>(), 50.0, 0.05);
  EXPECT_EQ((*imu)["type"], "sensor_msgs/Imu");
  EXPECT_NEAR(j["start_s"].get<double>(), 47.58, 0.01);
  EXPECT_NEAR(j["duration_s"].get<double>(), 61.2, 0.1);
  EXPECT_EQ(j["compression"], "bz2");

  const auto table = RunRoughlabel("inspect " + testing_util::TestDataPath("jackal_imu_odom.bag"));
  ASSERT_EQ(table.exit_code, 0);
  EXPECT_NE(table.stdout_text.find("/imu/data"), std::string::npos);
  EXPECT_NE(table.stdout_text.find("3061"), std::string::npos);
}

TEST(Inspect, ReadsABagWrittenByPythonRosbag) {
  const std::string dir = testing_util::MakeTempDir("python");
  for (const std::string compression : {"bz2", "lz4", "none"}) {
    const std::string bag = dir + "/py_" + compression + ".bag";
    const auto wrote = RunShell(std::string("/usr/bin/python3 ") + ROUGHLABEL_SOURCE_DIR +
                                "/tests/scripts/write_python_bag.py " + bag + " " + compression);
    ASSERT_EQ(wrote.exit_code, 0) << wrote.stderr_text;
    auto reader = io::BagReader::Open(bag);
    ASSERT_TRUE(reader.ok()) << reader.status().message();
    auto imu = (*reader)->ReadImu("/imu/data");
    ASSERT_TRUE(imu.ok());
    ASSERT_EQ(imu->size(), 100u);
    EXPECT_NEAR((*imu)[99].t_s, 10.99, 1e-9);
    EXPECT_NEAR((*imu)[99].accel_mps2.z(), 9.81 + 0.099, 1e-12);
    auto odom = (*reader)->ReadSpeed("/odom");
    ASSERT_TRUE(odom.ok());
    EXPECT_EQ(odom->size(), 50u);
    EXPECT_DOUBLE_EQ((*odom)[0].speed_mps, 1.5);
    auto twist = (*reader)->ReadSpeed("/twist");
    ASSERT_TRUE(twist.ok());
    EXPECT_DOUBLE_EQ((*twist)[0].speed_mps, 2.5);
    auto info = (*reader)->ReadCameraInfo("/camera_info");
    ASSERT_TRUE(info.ok() && info->has_value());
    EXPECT_DOUBLE_EQ((*info)->P(0, 2), 3.5);
    int frames = 0;
    ASSERT_TRUE((*reader)
                    ->ForEachFrame("/image", "",
                                   [&](const io::ImageFrame& f, const io::ImageFrame*) {
                                     EXPECT_EQ(f.index, frames);
                                     EXPECT_EQ(f.image.at<cv::Vec3b>(0, 1)[0],
                                               (frames * 40 + 3) % 256);
                                     ++frames;
                                     return Status::Ok();
                                   })
                    .ok());
    EXPECT_EQ(frames, 3);
    const auto inspected = RunRoughlabel("inspect --json " + bag);
    ASSERT_EQ(inspected.exit_code, 0) << inspected.stderr_text;
    const auto j = nlohmann::json::parse(inspected.stdout_text);
    EXPECT_EQ(j["compression"], compression);
    EXPECT_NEAR((*FindTopic(j, "/imu/data"))["rate_hz"].get<double>(), 100.0, 1e-6);
  }
}

TEST(Inspect, BadInputsExitOneWithAReason) {
  const std::string dir = testing_util::MakeTempDir("bad");
  auto missing = RunRoughlabel("inspect " + dir + "/nope.bag");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.stderr_text.find("does not exist"), std::string::npos) << missing.stderr_text;

  std::ifstream in(testing_util::TestDataPath("jackal_imu_odom.bag"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir + "/truncated.bag", std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  auto truncated = RunRoughlabel("inspect " + dir + "/truncated.bag");
  EXPECT_EQ(truncated.exit_code, 1);
  EXPECT_NE(truncated.stderr_text.find("truncated.bag"), std::string::npos);

  std::string corrupt = bytes;
  for (size_t i = 5000; i < 9000; ++i) corrupt[i] = static_cast<char>(i * 31);  // chunk data
  std::ofstream(dir + "/corrupt.bag", std::ios::binary) << corrupt;
  auto corrupted = RunRoughlabel("inspect " + dir + "/corrupt.bag");
  EXPECT_EQ(corrupted.exit_code, 1) << corrupted.stdout_text;
  EXPECT_NE(corrupted.stderr_text.find("corrupt"), std::string::npos) << corrupted.stderr_text;

  auto no_arg = RunRoughlabel("inspect");
  EXPECT_EQ(no_arg.exit_code, 1);
  auto unknown = RunRoughlabel("frobnicate");
  EXPECT_EQ(unknown.exit_code, 1);
}

}  // namespace
}  // namespace roughlabel
