// Real sensor formats end to end (issue 18, encodings and rates): `simulate` writes the camera
// as bgra8, mono16 or a Bayer mosaic, the depth as 16UC1 or compressedDepth, the sensors at other
// rates; `label` reads each. IMU labels do not depend on the image encoding (the same bytes as
// rgb8), p2p labels from millimetre depth agree with those from 32FC1 metres.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "tests/test_util.h"

namespace roughlabel {
namespace {

using testing_util::MakeTempDir;
using testing_util::RunRoughlabel;
namespace fs = std::filesystem;

const char kSmall[] =
    "--duration_s 8 --camera_width 256 --camera_height 136 --camera_fx 150 --camera_fy 150 "
    "--truth_label_rows 75";
const char kLabel[] =
    "--start_width_px 181 --max_label_rows 75 --overlays=false --plots=false --progress=false";

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Simulates `flags` into dir/name and labels it with the true rig (and --p2p) into
// dir/name_labels.
void SimulateAndLabel(const std::string& dir, const std::string& name, const std::string& flags) {
  const std::string s = dir + "/" + name;
  const auto sim = RunRoughlabel("simulate " + std::string(kSmall) + " " + flags + " --out " + s);
  ASSERT_EQ(sim.exit_code, 0) << flags << "\n" << sim.stderr_text;
  const auto label = RunRoughlabel("label --bag " + s + "/session.bag --rig " + s +
                                   "/truth/rig.yaml --p2p " + kLabel + " --out " + s + "_labels");
  ASSERT_EQ(label.exit_code, 0) << flags << "\n" << label.stderr_text;
}

// Every labels_imu PNG of a equals b's, byte for byte (and there are some).
void ExpectSameImuLabels(const std::string& a, const std::string& b) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(a + "/labels_imu")) {
    const std::string other = b + "/labels_imu/" + e.path().filename().string();
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_EQ(Read(e.path().string()), Read(other)) << other;
    ++n;
  }
  EXPECT_GT(n, 50);
}

double P2PGlobalAccuracy(const std::string& gt, const std::string& pred) {
  const auto r = RunRoughlabel("evaluate --gt " + gt + " --pred " + pred +
                               " --gt_subdir labels_p2p --pred_subdir labels_p2p");
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
  std::smatch m;
  const std::regex acc("Global Acc ([0-9.]+)");
  return std::regex_search(r.stdout_text, m, acc) ? std::stod(m[1]) : -1.0;
}

TEST(SensorFormats, CameraEncodingsLabelLikeRgb8AndDepthEncodingsAgree) {
  const std::string dir = MakeTempDir("sensor_formats");
  SimulateAndLabel(dir, "rgb8", "");
  for (const char* encoding : {"bgra8", "mono16", "bayer_grbg8"}) {
    SimulateAndLabel(dir, encoding, std::string("--image_encoding ") + encoding);
    ExpectSameImuLabels(dir + "/rgb8_labels", dir + "/" + encoding + "_labels");
    // The depth is the same 32FC1: so are the p2p labels.
    EXPECT_DOUBLE_EQ(P2PGlobalAccuracy(dir + "/rgb8_labels", dir + "/" + encoding + "_labels"), 1.0)
        << encoding;
  }
  for (const char* depth : {"16UC1", "compressedDepth"}) {
    SimulateAndLabel(dir, depth, std::string("--depth_encoding ") + depth);
    ExpectSameImuLabels(dir + "/rgb8_labels", dir + "/" + depth + "_labels");
    // Millimetres instead of float metres: a few p2p pixels change class (measured 99.76 %).
    const double acc = P2PGlobalAccuracy(dir + "/rgb8_labels", dir + "/" + depth + "_labels");
    EXPECT_GT(acc, 0.98) << depth;
    EXPECT_LT(acc, 1.0) << depth;  // it is read as millimetres, not as the float image
  }
  // inspect --rig decodes the first message of each image topic and checks it against the rig.
  const std::string cd = dir + "/compressedDepth";
  const auto inspect =
      RunRoughlabel("inspect " + cd + "/session.bag --rig " + cd + "/truth/rig.yaml");
  ASSERT_EQ(inspect.exit_code, 0) << inspect.stderr_text;
  EXPECT_NE(
      inspect.stdout_text.find(
          "sensor_msgs/CompressedImage, 80 messages at 10.00 Hz; compressedDepth -> 256x136 depth"),
      std::string::npos)
      << inspect.stdout_text;
  EXPECT_NE(inspect.stdout_text.find("rig topics: ok"), std::string::npos) << inspect.stdout_text;
  const auto bayer = RunRoughlabel("inspect " + dir + "/bayer_grbg8/session.bag --rig " + dir +
                                   "/bayer_grbg8/truth/rig.yaml");
  EXPECT_NE(bayer.stdout_text.find("bayer_grbg8 -> 256x136 RGB"), std::string::npos)
      << bayer.stdout_text;
  // A rig naming a depth topic the bag does not have: a problem, named.
  std::string rig = Read(cd + "/truth/rig.yaml");
  rig.replace(rig.find("depth: /camera/depth"), 20, "depth: /camera/nodepth");
  std::ofstream(dir + "/wrong_rig.yaml") << rig;
  const auto wrong =
      RunRoughlabel("inspect " + cd + "/session.bag --rig " + dir + "/wrong_rig.yaml");
  EXPECT_NE(wrong.stdout_text.find("/camera/nodepth"), std::string::npos) << wrong.stdout_text;
  EXPECT_NE(wrong.stdout_text.find("PROBLEM not in the bag"), std::string::npos)
      << wrong.stdout_text;
  EXPECT_NE(wrong.stdout_text.find("rig topics: 1 problem(s)"), std::string::npos)
      << wrong.stdout_text;
}

TEST(SensorFormats, OtherRatesAreSimulatedExactlyAndLabeled) {
  const std::string dir = MakeTempDir("sensor_rates");
  // IMU 400 Hz needs a 0.5 ms simulation step (SimulationStepFor); odometry 10 Hz, camera 15 Hz.
  const std::string s = dir + "/s";
  const auto sim =
      RunRoughlabel("simulate " + std::string(kSmall) +
                    " --imu_rate_hz 400 --odom_rate_hz 10 --camera_rate_hz 15 --out " + s);
  ASSERT_EQ(sim.exit_code, 0) << sim.stderr_text;
  const auto inspect = RunRoughlabel("inspect " + s + "/session.bag");
  ASSERT_EQ(inspect.exit_code, 0) << inspect.stderr_text;
  // 8 s: 3201 IMU samples (t = 0 .. 8 s), 81 odometry messages, ~120 images (1 % dropped).
  EXPECT_TRUE(std::regex_search(inspect.stdout_text,
                                std::regex("/imu/data +sensor_msgs/Imu +3201 +400\\.000")))
      << inspect.stdout_text;
  EXPECT_TRUE(
      std::regex_search(inspect.stdout_text, std::regex("/odom +nav_msgs/Odometry +81 +10\\.000")))
      << inspect.stdout_text;
  EXPECT_TRUE(std::regex_search(inspect.stdout_text, std::regex("15\\.0[0-9]* ")))
      << inspect.stdout_text;
  const auto label = RunRoughlabel("label --bag " + s + "/session.bag --rig " + s +
                                   "/truth/rig.yaml --trajectory " + s + "/truth/trajectory.csv " +
                                   kLabel + " --out " + dir + "/labels");
  ASSERT_EQ(label.exit_code, 0) << label.stderr_text;
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(label.stdout_text, m, std::regex("labeled ([0-9]+) of ([0-9]+) frames")))
      << label.stdout_text;
  EXPECT_GT(std::stoi(m[2]), 110);
  EXPECT_GT(std::stod(m[1]) / std::stod(m[2]), 0.85);
  // A rate whose period is no whole number of steps even at 20 x finer is refused.
  const auto odd =
      RunRoughlabel("simulate " + std::string(kSmall) + " --imu_rate_hz 333 --out " + dir + "/odd");
  EXPECT_EQ(odd.exit_code, 1);
  EXPECT_NE(odd.stderr_text.find("is not a whole number of simulation steps"), std::string::npos)
      << odd.stderr_text;
}

}  // namespace
}  // namespace roughlabel
