// `roughlabel label --p2p`: point-to-plane labels on the IMU label mask (SPEC §7, §10), on a
// hand-made bag whose depth images see a flat ground plane (roughness 0 everywhere) with one
// step-shaped ridge.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/core.hpp>

#include "roughlabel/io/bag_writer.h"
#include "roughlabel/io/files.h"
#include "tests/test_util.h"

namespace roughlabel {
namespace {

using testing_util::MakeTempDir;
using testing_util::RunRoughlabel;

constexpr int kW = 320, kH = 240;
constexpr double kF = 250.0, kCx = 159.3, kCy = 119.3;

const char* kRig = R"(topics: {imu: /imu/data, odom: /odom, image: /camera/left/image_rect_color,
         depth: /camera/depth, camera_info: /camera/left/camera_info}
camera: {width: 320, height: 240, fx: 250, fy: 250, cx: 159.3, cy: 119.3}
imu_from_robot: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
cam_from_robot: [0, -1, 0, 0, 0, 0, -1, 0, 1, 0, 0, 0, 0, 0, 0, 1]
path_height_m: 2.0
gravity_mps2: 9.81
time_offset_s: 0.0
)";

// Depth of the ground plane 2 m below the camera (y_cam = 2): z = 2 f / (v - cy); NaN above
// the horizon. `ridge`: right of column 200 the ground is 0.15 m higher (y_cam = 1.85): a
// step, within the 0.2 m kernel, so the pixels along its edge are rough.
cv::Mat GroundDepth(bool ridge) {
  cv::Mat d(kH, kW, CV_32FC1, cv::Scalar(std::nanf("")));
  for (int v = 0; v < kH; ++v) {
    if (v - kCy < 1.0) continue;
    for (int u = 0; u < kW; ++u) {
      const double height = ridge && u >= 200 ? 1.85 : 2.0;
      d.at<float>(v, u) = static_cast<float>(height * kF / (v - kCy));
    }
  }
  return d;
}

std::string WriteSession(const std::string& dir) {
  const std::string bag = dir + "/drive.bag";
  auto w = io::BagWriter::Create(bag);
  EXPECT_TRUE(w.ok());
  for (int i = 0; i < 600; ++i) {
    ImuSample s;
    s.t_s = 50.0 + i * 0.005;
    s.accel_mps2 = Eigen::Vector3d(0, 0, 9.81 + (i % 2 ? 3.0 : -3.0));
    EXPECT_TRUE((*w)->WriteImu("/imu/data", s).ok());
    if (i % 4 == 0) {
      EXPECT_TRUE((*w)->WriteOdometry("/odom", SpeedSample{s.t_s, 10.0, 0.0}).ok());
    }
  }
  for (int k = 0; k < 4; ++k) {
    const double t = 50.0 + 0.3 * k + 0.001;
    cv::Mat rgb(kH, kW, CV_8UC3, cv::Scalar(100, 120, 80));
    EXPECT_TRUE((*w)->WriteImage("/camera/left/image_rect_color", t, rgb, "rgb8").ok());
    EXPECT_TRUE((*w)->WriteImage("/camera/depth", t, GroundDepth(k == 1), "32FC1").ok());
  }
  EXPECT_TRUE((*w)->Close().ok());
  EXPECT_TRUE(io::WriteFileAtomic(dir + "/rig.yaml", kRig).ok());
  return bag;
}

TEST(LabelP2PE2E, FlatGroundIsClassZeroOnTheImuMask) {
  const std::string dir = MakeTempDir("p2p");
  const std::string bag = WriteSession(dir);
  const std::string out = dir + "/out";
  const auto run = RunRoughlabel("label --bag " + bag + " --rig " + dir + "/rig.yaml --out " + out +
                                 " --p2p --progress=false --start_width_px=151");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  for (const char* name : {"000000", "000002"}) {
    const auto imu = io::ReadImage(out + "/labels_imu/" + name + ".png");
    const auto p2p = io::ReadImage(out + "/labels_p2p/" + name + ".png");
    const auto dist = io::ReadImage(out + "/p2p_distance/" + name + ".tiff");
    ASSERT_TRUE(imu.ok() && p2p.ok() && dist.ok()) << name;
    ASSERT_EQ(p2p->type(), CV_8UC1);
    ASSERT_EQ(dist->type(), CV_32FC1);
    int valued = 0;
    for (int r = 0; r < kH; ++r) {
      for (int c = 0; c < kW; ++c) {
        const bool on_mask = imu->at<uint8_t>(r, c) != 4;
        const float d = dist->at<float>(r, c);
        if (!on_mask) {
          EXPECT_EQ(p2p->at<uint8_t>(r, c), 4);
          EXPECT_TRUE(std::isnan(d));
          continue;
        }
        if (std::isnan(d)) continue;
        ++valued;
        EXPECT_LT(d, 1e-3) << r << "," << c;
        EXPECT_EQ(p2p->at<uint8_t>(r, c), 0);
      }
    }
    EXPECT_GT(valued, 1000) << name;
    // The p2p overlay: the frame blended with each class's colour where p2p labeled, the
    // frame itself elsewhere (the IMU overlay is the other picture).
    const auto overlay = io::ReadImage(out + "/overlays_p2p/" + name + ".jpg");
    ASSERT_TRUE(overlay.ok()) << name << ": " << overlay.status().message();
    const auto image = io::ReadImage(out + "/images/" + name + ".png");
    ASSERT_TRUE(image.ok());
    ASSERT_EQ(overlay->size(), image->size());
    double on = 0, off = 0;
    int n_on = 0, n_off = 0;
    for (int r = 0; r < kH; r += 3) {
      for (int c = 0; c < kW; c += 3) {
        const cv::Vec3b a = overlay->at<cv::Vec3b>(r, c), b = image->at<cv::Vec3b>(r, c);
        const double diff = std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
        if (p2p->at<uint8_t>(r, c) == 4) {
          off += diff;
          ++n_off;
        } else {
          on += diff;
          ++n_on;
        }
      }
    }
    ASSERT_GT(n_on, 0);
    ASSERT_GT(n_off, 0);
    EXPECT_GT(on / n_on, 40.0) << name;    // class 0's blue at alpha 0.45 over the ground
    EXPECT_LT(off / n_off, 12.0) << name;  // JPEG's error only (and the path's dots)
  }
  // Frame 1 has a 0.15 m step at column 200: pixels next to it are rough (class >= 1), the
  // flat parts away from it stay class 0.
  const auto ridge = io::ReadImage(out + "/labels_p2p/000001.png");
  ASSERT_TRUE(ridge.ok());
  const cv::Mat rough = (*ridge >= 1) & (*ridge <= 3);
  EXPECT_GT(cv::countNonZero(rough), 50);
  EXPECT_EQ(cv::countNonZero(rough(cv::Rect(0, 0, 150, kH))), 0);
  std::ifstream frames(out + "/frames.csv");
  std::string header;
  std::getline(frames, header);
  EXPECT_NE(header.find("p2p_pixels"), std::string::npos);
}

TEST(LabelP2PE2E, AllValidNeighboursAndBadMode) {
  const std::string dir = MakeTempDir("p2p_all");
  const std::string bag = WriteSession(dir);
  auto run = RunRoughlabel("label --bag " + bag + " --rig " + dir + "/rig.yaml --out " + dir +
                           "/out --p2p --p2p_neighbors=all_valid --p2p_mode=max --progress=false");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  EXPECT_TRUE(io::FileExists(dir + "/out/labels_p2p/000000.png"));
  run = RunRoughlabel("label --bag " + bag + " --rig " + dir + "/rig.yaml --out " + dir +
                      "/out2 --p2p --p2p_mode=median");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.stderr_text.find("median"), std::string::npos) << run.stderr_text;
  run = RunRoughlabel("label --bag " + bag + " --rig " + dir + "/rig.yaml --out " + dir +
                      "/out3 --p2p --p2p_radius_m=-1");
  EXPECT_EQ(run.exit_code, 1);
}

}  // namespace
}  // namespace roughlabel
