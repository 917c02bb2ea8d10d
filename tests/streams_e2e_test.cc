// End-to-end tests of the sensor-stream checks (issue 15) on hand-made bags: a NaN sample is
// dropped and counted, a broken stream, a stamp jump, a camera an hour off the IMU and a
// rotated IMU are refused with the reason, and a calibration that failed is not used.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <sstream>

#include "roughlabel/io/bag_writer.h"
#include "roughlabel/io/files.h"
#include "tests/test_util.h"

namespace roughlabel {
namespace {

using testing_util::MakeTempDir;
using testing_util::RunRoughlabel;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kT0 = 100.0;
constexpr double kImuDt = 0.005;  // 200 Hz, 6 s
constexpr int kImuCount = 1200;
constexpr int kFrames = 25;  // 5 Hz
constexpr int kW = 160, kH = 120;

// A straight drive at 5 m/s; `edit` changes IMU sample i (stamp, accel, gyro) before writing,
// `camera_shift_s` moves the camera stamps.
struct DriveBag {
  std::function<void(int, ImuSample*)> edit_imu = [](int, ImuSample*) {};
  double camera_shift_s = 0.0;
};

void WriteDrive(const std::string& path, const DriveBag& d) {
  auto w = io::BagWriter::Create(path);
  ASSERT_TRUE(w.ok()) << w.status().message();
  for (int i = 0; i < kImuCount; ++i) {
    ImuSample s;
    s.t_s = kT0 + i * kImuDt;
    s.accel_mps2 = Eigen::Vector3d(0.0, 0.0, 9.81 + (i % 2 == 0 ? 1.0 : -1.0));
    d.edit_imu(i, &s);
    ASSERT_TRUE((*w)->WriteImu("/imu/data", s).ok());
    if (i % 4 == 0) {
      ASSERT_TRUE((*w)->WriteOdometry("/odom", SpeedSample{kT0 + i * kImuDt, 5.0, 0.0}).ok());
    }
  }
  Eigen::Matrix3d K;
  K << 120, 0, 79.5, 0, 120, 59.5, 0, 0, 1;
  Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();
  P.leftCols<3>() = K;
  for (int k = 0; k < kFrames; ++k) {
    const double t = kT0 + k * 0.2 + 0.001 + d.camera_shift_s;
    ASSERT_TRUE((*w)->WriteCameraInfo("/camera/left/camera_info", t, kW, kH, K, P).ok());
    cv::Mat img(kH, kW, CV_8UC3, cv::Scalar(40 + k, 90, 140));
    ASSERT_TRUE((*w)->WriteImage("/camera/left/image_rect_color", t, img, "rgb8").ok());
  }
  ASSERT_TRUE((*w)->Close().ok());
}

std::string RigYaml(const std::string& imu_from_robot = "1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0") {
  return "topics: {imu: /imu/data, odom: /odom, image: /camera/left/image_rect_color,\n"
         "         depth: /camera/depth, camera_info: /camera/left/camera_info}\n"
         "camera: {width: 160, height: 120, fx: 120, fy: 120, cx: 79.5, cy: 59.5}\n"
         "imu_from_robot: [" +
         imu_from_robot +
         ", 0, 0, 0, 1]\n"
         "cam_from_robot: [0, -1, 0, 0, 0, 0, -1, 0, 1, 0, 0, 0, 0, 0, 0, 1]\n"
         "path_height_m: 2.0\ngravity_mps2: 9.81\ntime_offset_s: 0.0\n";
}

struct Session {
  std::string dir, bag, rig, out;
};

Session Make(const std::string& name, const DriveBag& d, const std::string& rig_yaml = RigYaml()) {
  Session s;
  s.dir = MakeTempDir(name);
  s.bag = s.dir + "/drive.bag";
  s.rig = s.dir + "/rig.yaml";
  s.out = s.dir + "/out";
  WriteDrive(s.bag, d);
  EXPECT_TRUE(io::WriteFileAtomic(s.rig, rig_yaml).ok());
  return s;
}

testing_util::CommandResult Label(const Session& s, const std::string& extra = "") {
  return RunRoughlabel("label --bag " + s.bag + " --rig " + s.rig + " --out " + s.out +
                       " --progress=false --overlays=false --plots=false" + extra);
}

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(StreamsE2E, OneNaNImuSampleIsDroppedAndCounted) {
  DriveBag d;
  d.edit_imu = [](int i, ImuSample* s) {
    if (i == 300) s->accel_mps2.z() = kNaN;
  };
  const Session s = Make("one_nan", d);
  const auto run = Label(s);
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto manifest = io::ReadFile(s.out + "/manifest.json");
  ASSERT_TRUE(manifest.ok());
  const auto j = nlohmann::json::parse(*manifest);
  EXPECT_EQ(j["counts"]["non_finite_dropped"]["imu"], 1);
  EXPECT_EQ(j["counts"]["non_finite_dropped"]["odom"], 0);
  EXPECT_EQ(j["counts"]["imu_samples"], kImuCount - 1);
  // Labeled like the clean drive: every frame that sees the path.
  const int labeled = j["counts"]["frames_labeled"];
  EXPECT_GE(labeled, 20) << run.stdout_text;
  EXPECT_TRUE(Has(run.stdout_text, "(1 IMU and 0 odometry samples with NaN/inf dropped)"))
      << run.stdout_text;
}

TEST(StreamsE2E, ManyNaNSamplesAreRefused) {
  DriveBag d;
  d.edit_imu = [](int i, ImuSample* s) {
    if (i % 50 == 7) s->gyro_radps.x() = kNaN;  // 24 of 1200: 2 %
  };
  const Session s = Make("many_nan", d);
  const auto run = Label(s);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(Has(run.stderr_text, "has 24 of 1200 samples with a NaN")) << run.stderr_text;
  EXPECT_FALSE(io::FileExists(s.out + "/manifest.json"));
}

TEST(StreamsE2E, AnHourLongStampJumpIsRefused) {
  DriveBag d;
  d.edit_imu = [](int i, ImuSample* s) {
    if (i >= 600) s->t_s += 3600.0;
  };
  const Session s = Make("jump", d);
  const auto run = Label(s);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(Has(run.stderr_text, "jumps by 3600")) << run.stderr_text;
  EXPECT_TRUE(Has(run.stderr_text, "rosbag filter")) << run.stderr_text;
}

TEST(StreamsE2E, AllIdenticalStampsAreRefused) {
  DriveBag d;
  d.edit_imu = [](int, ImuSample* s) { s->t_s = kT0; };
  const Session s = Make("identical", d);
  const auto run = Label(s);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(Has(run.stderr_text, "do not advance")) << run.stderr_text;
}

TEST(StreamsE2E, CameraAnHourOffTheImuIsRefusedWithBothRanges) {
  DriveBag d;
  d.camera_shift_s = 3600.0;
  const Session s = Make("camera_hour", d);
  const auto run = Label(s);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(Has(run.stderr_text, "labeled only 0 of 25 frames (25 no_imu)")) << run.stderr_text;
  EXPECT_TRUE(Has(run.stderr_text, "the camera stamps 3700.001..3704.801 s")) << run.stderr_text;
  EXPECT_TRUE(Has(run.stderr_text, "IMU stamps 100..105.995 s")) << run.stderr_text;
  // Refused after the frames: the run is not marked finished ("complete": false), frames.csv
  // stays for the reasons.
  EXPECT_EQ(io::ReadFile(s.out + "/manifest.json").value().find("\"complete\": true"),
            std::string::npos);
}

TEST(StreamsE2E, ASyncSettingThatLabelsNothingFails) {
  const Session s = Make("sync_gap", DriveBag());
  // No frame is stamped exactly on an IMU sample (1 ms off): a zero sync gap labels none.
  const auto run = Label(s, " --max_sync_gap_s=0");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(Has(run.stderr_text, "labeled only 0 of 25 frames (25 no_imu)")) << run.stderr_text;
  EXPECT_TRUE(Has(run.stderr_text, "see frames.csv")) << run.stderr_text;
}

TEST(StreamsE2E, UpsideDownImuIsRefusedWithTheFix) {
  DriveBag d;
  d.edit_imu = [](int, ImuSample* s) { s->accel_mps2.z() = -s->accel_mps2.z(); };
  const Session s = Make("upside_down", d);
  const auto run = Label(s);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(Has(run.stderr_text, "along robot -z")) << run.stderr_text;
  EXPECT_TRUE(Has(run.stderr_text, "180 deg rotation about the robot's x axis")) << run.stderr_text;
  // With the rotation in the rig (Rx(180): y -> -y, z -> -z) it labels.
  ASSERT_TRUE(io::WriteFileAtomic(s.rig, RigYaml("1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0")).ok());
  const auto fixed = Label(s);
  EXPECT_EQ(fixed.exit_code, 0) << fixed.stderr_text;
}

TEST(StreamsE2E, ARotatedImuRigIsRefused) {
  // The IMU is mounted level but the rig says it is rolled by 90 deg: gravity on robot y.
  const Session s = Make("rotated_rig", DriveBag(), RigYaml("1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0"));
  const auto run = Label(s);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(Has(run.stderr_text, "along robot ")) << run.stderr_text;
  EXPECT_TRUE(Has(run.stderr_text, "90 deg rotation about the robot's x axis")) << run.stderr_text;
}

TEST(StreamsE2E, LabelRefusesAFailedOrNaNCalibration) {
  const Session s = Make("bad_calibration", DriveBag());
  const std::string failed = s.dir + "/failed.yaml";
  ASSERT_TRUE(io::WriteFileAtomic(failed, RigYaml() +
                                              "calibration:\n  verdict: \"failed: the solve did "
                                              "not converge (NO_CONVERGENCE)\"\n")
                  .ok());
  auto run = Label(s, " --calibration " + failed);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(Has(run.stderr_text, "is not usable (calibrate's verdict: failed: the solve"))
      << run.stderr_text;
  const std::string nan_sigma = s.dir + "/nan_sigma.yaml";
  ASSERT_TRUE(
      io::WriteFileAtomic(nan_sigma, RigYaml() + "std_devs:\n  time_offset_s: .nan\n").ok());
  run = Label(s, " --calibration " + nan_sigma);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(Has(run.stderr_text, "non-finite standard deviation for time_offset_s"))
      << run.stderr_text;
  std::string nan_offset_yaml = RigYaml();
  nan_offset_yaml.replace(nan_offset_yaml.find("time_offset_s: 0.0"), 18, "time_offset_s: .nan");
  const std::string nan_offset = s.dir + "/nan_offset.yaml";
  ASSERT_TRUE(io::WriteFileAtomic(nan_offset, nan_offset_yaml).ok());
  run = Label(s, " --calibration " + nan_offset);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(Has(run.stderr_text, "time_offset_s")) << run.stderr_text;
  // A usable one is used.
  const std::string good = s.dir + "/good.yaml";
  ASSERT_TRUE(io::WriteFileAtomic(good, RigYaml() + "calibration:\n  verdict: usable\n").ok());
  run = Label(s, " --calibration " + good);
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
}

TEST(StreamsE2E, ANaNTimeOffsetInTheRigIsRefused) {
  std::string rig = RigYaml();
  rig.replace(rig.find("time_offset_s: 0.0"), 18, "time_offset_s: .nan");
  const Session s = Make("nan_offset_rig", DriveBag(), rig);
  const auto run = Label(s);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(Has(run.stderr_text, "time_offset_s")) << run.stderr_text;
  EXPECT_FALSE(io::FileExists(s.out + "/frames.csv"));
}

TEST(StreamsE2E, CalibrateRefusesBrokenStreamsBeforeAnyWork) {
  DriveBag d;
  d.edit_imu = [](int i, ImuSample* s) {
    if (i % 50 == 7) s->accel_mps2.x() = kNaN;  // 2 %
  };
  const Session s = Make("calibrate_nan", d);
  auto run = RunRoughlabel("calibrate --bag " + s.bag + " --rig " + s.rig + " --out " + s.dir +
                           "/cal/C.yaml");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(Has(run.stderr_text, "has 24 of 1200 samples with a NaN")) << run.stderr_text;
  DriveBag jump;
  jump.edit_imu = [](int i, ImuSample* s) {
    if (i >= 600) s->t_s += 7200.0;
  };
  const Session j = Make("calibrate_jump", jump);
  run = RunRoughlabel("calibrate --bag " + j.bag + " --rig " + j.rig + " --out " + j.dir +
                      "/cal/C.yaml");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(Has(run.stderr_text, "jumps by 7200")) << run.stderr_text;
  EXPECT_FALSE(io::FileExists(j.dir + "/cal/C.yaml"));
}

TEST(StreamsE2E, InspectPrintsTheImuGravityDirection) {
  // The rig rolls the IMU by +90 deg about x (imu_from_robot = Rx(-90)): robot +z is imu +y.
  const Session s =
      Make("inspect_gravity", DriveBag(), RigYaml("1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0"));
  const auto rig_only = RunRoughlabel("inspect --rig " + s.rig);
  EXPECT_EQ(rig_only.exit_code, 0) << rig_only.stderr_text;
  EXPECT_TRUE(Has(rig_only.stdout_text, "along imu (0.000, 1.000, 0.000), i.e. imu +y"))
      << rig_only.stdout_text;
  // The bag's IMU reads +g on its own z: under this rig that is robot -y.
  const auto with_bag = RunRoughlabel("inspect " + s.bag + " --rig " + s.rig);
  EXPECT_EQ(with_bag.exit_code, 0) << with_bag.stderr_text;
  EXPECT_TRUE(Has(with_bag.stdout_text, "robot -y, 90.0 deg from +z (1200 samples): WRONG"))
      << with_bag.stdout_text;
  EXPECT_TRUE(Has(with_bag.stdout_text, "-90 deg rotation about the robot's x axis"))
      << with_bag.stdout_text;
}

}  // namespace
}  // namespace roughlabel
