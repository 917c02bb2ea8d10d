// End-to-end tests of `roughlabel label` on hand-made bags: a known straight and a known
// curved drive, with label images checked pixel by pixel against values computed here from
// first principles (closed-form path, pinhole projection by hand, SPEC §6 rules), plus the
// real Jackal bag with --no_images, reruns and bad inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <opencv2/core.hpp>
#include <sstream>

#include "roughlabel/io/bag_writer.h"
#include "roughlabel/io/files.h"
#include "tests/test_util.h"

namespace roughlabel {
namespace {

using testing_util::MakeTempDir;
using testing_util::RunRoughlabel;
using testing_util::TestDataPath;

// The drive.
constexpr double kT0 = 100.0;
constexpr double kImuDt = 0.005;  // 200 Hz
constexpr int kImuCount = 1200;   // 6 s
constexpr double kSpeed = 12.0;   // m/s
constexpr double kCamDt = 0.2;    // 5 Hz
constexpr double kCamJitter = 0.0013;
constexpr int kFrames = 32;  // the last ones are after the IMU ends
// The camera: at the robot origin looking straight ahead, 2 m above the ground.
constexpr int kW = 320, kH = 240;
constexpr double kF = 250.0, kCx = 159.3, kCy = 119.3, kHeight = 2.0;
// Labeler settings passed as flags.
constexpr int kStartWidth = 151, kMaxRows = 50;

double Amplitude(double t_rel) {
  if (t_rel < 1.5) return 1.0;  // a^2 = 1     -> class 0
  if (t_rel < 3.0) return 5.0;  // a^2 = 25    -> class 2
  if (t_rel < 4.5) return 3.5;  // a^2 = 12.25 -> class 1
  return 7.0;                   // a^2 = 49    -> class 3
}
double A(int i) { return (i % 2 == 0 ? 1.0 : -1.0) * Amplitude(i * kImuDt); }

std::string RigYaml() {
  std::ostringstream y;
  y << "topics: {imu: /imu/data, odom: /odom, image: /camera/left/image_rect_color,\n"
       "         depth: /camera/depth, camera_info: /camera/left/camera_info}\n"
       "camera: {width: "
    << kW << ", height: " << kH << ", fx: " << kF << ", fy: " << kF << ", cx: " << kCx
    << ", cy: " << kCy
    << "}\n"
       "imu_from_robot: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n"
       "cam_from_robot: [0, -1, 0, 0, 0, 0, -1, 0, 1, 0, 0, 0, 0, 0, 0, 1]\n"
       "path_height_m: "
    << kHeight << "\ngravity_mps2: 9.81\ntime_offset_s: 0.0\n";
  return y.str();
}

cv::Mat FrameImage(int k) {
  cv::Mat img(kH, kW, CV_8UC3);
  for (int r = 0; r < kH; ++r) {
    for (int c = 0; c < kW; ++c) {
      img.at<cv::Vec3b>(r, c) = cv::Vec3b((r * 3 + k) % 256, (c * 2) % 256, 90 + (r > kH / 2) * 60);
    }
  }
  return img;
}

void WriteBag(const std::string& path, double yaw_rate, bool camera_info,
              int info_width_delta = 0) {
  auto w = io::BagWriter::Create(path);
  ASSERT_TRUE(w.ok()) << w.status().message();
  for (int i = 0; i < kImuCount; ++i) {
    ImuSample s;
    s.t_s = kT0 + i * kImuDt;
    s.accel_mps2 = Eigen::Vector3d(0.0, 0.0, 9.81 + A(i));
    s.gyro_radps = Eigen::Vector3d(0.0, 0.0, yaw_rate);
    ASSERT_TRUE((*w)->WriteImu("/imu/data", s).ok());
    if (i % 4 == 0) {
      ASSERT_TRUE((*w)->WriteOdometry("/odom", SpeedSample{s.t_s, kSpeed, yaw_rate}).ok());
    }
  }
  Eigen::Matrix3d K;
  K << kF, 0, kCx, 0, kF, kCy, 0, 0, 1;
  Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();
  P.leftCols<3>() = K;
  for (int k = 0; k < kFrames; ++k) {
    const double t = kT0 + k * kCamDt + kCamJitter;
    if (camera_info) {
      ASSERT_TRUE(
          (*w)->WriteCameraInfo("/camera/left/camera_info", t, kW + info_width_delta, kH, K, P)
              .ok());
    }
    ASSERT_TRUE((*w)->WriteImage("/camera/left/image_rect_color", t, FrameImage(k), "rgb8").ok());
  }
  ASSERT_TRUE((*w)->Close().ok());
}

// ---- The reference, from first principles. ----

// mean_smooth: centred mean of a^2 over 25 before and 25 after, clamped at the ends.
std::vector<double> ReferenceMetric() {
  std::vector<double> m(kImuCount);
  for (int i = 0; i < kImuCount; ++i) {
    double sum = 0.0;
    int n = 0;
    for (int j = std::max(0, i - 25); j <= std::min(kImuCount - 1, i + 25); ++j, ++n) {
      sum += A(j) * A(j);
    }
    m[i] = sum / n;
  }
  return m;
}

int CoarseClass(double m) { return std::min(35L, std::max(0L, std::lround(m))) / 9; }

struct Expected {
  bool labeled = false;
  std::string reason;
  cv::Mat classes, metric;
  int start = -1;
};

Expected Reference(int k, double yaw_rate, const std::vector<double>& metric) {
  Expected e;
  const double t = kT0 + k * kCamDt + kCamJitter;
  if (t > kT0 + (kImuCount - 1) * kImuDt + 0.1) {
    e.reason = "no_imu";
    return e;
  }
  int s = 0;
  while (s < kImuCount && kT0 + s * kImuDt < t) ++s;
  if (s == kImuCount) {  // no sample at or after the frame: nothing ahead to label with
    e.reason = "no_imu";
    return e;
  }
  e.start = s;
  // Eq. 4.1 with constant v and w moves along chords of a circle of radius
  // R' = v dt / (2 sin(w dt / 2)); relative to the start pose after n steps:
  // x = R' sin(n w dt), y = R' (1 - cos(n w dt)); straight: x = n v dt.
  struct Pt {
    double u, v, m;
  };
  std::vector<Pt> kept;
  bool entered = false;
  for (int j = s; j < kImuCount; ++j) {
    const int n = j - s;
    double x, y;
    if (yaw_rate == 0.0) {
      x = n * kSpeed * kImuDt;
      y = 0.0;
    } else {
      const double r = kSpeed * kImuDt / (2.0 * std::sin(yaw_rate * kImuDt / 2.0));
      x = r * std::sin(n * yaw_rate * kImuDt);
      y = r * (1.0 - std::cos(n * yaw_rate * kImuDt));
    }
    // Camera at the origin, optical axes: x_cam = (-y, h, x).
    bool inside = x > 0.0;
    double u = 0, v = 0;
    if (inside) {
      u = kCx + kF * (-y) / x;
      v = kCy + kF * kHeight / x;
      inside = u >= -0.5 && u < kW - 0.5 && v >= -0.5 && v < kH - 0.5;
    }
    if (inside) {
      entered = true;
      kept.push_back({u, v, metric[j]});
    } else if (entered) {
      break;
    }
  }
  if (kept.empty()) {
    e.reason = "path_not_in_view";
    return e;
  }
  // SPEC §6: walk from the bottom-most point; paint; fill gaps; clear rows above the limit.
  size_t first = 0;
  for (size_t i = 0; i < kept.size(); ++i) {
    if (kept[i].v > kept[first].v) first = i;
  }
  e.metric = cv::Mat(kH, kW, CV_32FC1, cv::Scalar(NAN));
  e.classes = cv::Mat(kH, kW, CV_8UC1, cv::Scalar(4));
  struct Row {
    bool on = false;
    double c = 0, h = 0, m = 0;
  };
  std::vector<Row> rows(kH);
  auto paint = [&](int row, long c, long h, double m) {
    for (long col = std::max(0L, c - h); col <= std::min<long>(kW - 1, c + h); ++col) {
      e.metric.at<float>(row, col) = static_cast<float>(m);
      e.classes.at<uint8_t>(row, col) = static_cast<uint8_t>(CoarseClass(m));
    }
  };
  for (size_t i = first; i < kept.size(); ++i) {
    const long h = kStartWidth / 2 - static_cast<long>(i - first);
    if (h < 0) break;
    const int row = static_cast<int>(std::lround(kept[i].v));
    const long c = std::lround(kept[i].u);
    paint(row, c, h, kept[i].m);
    rows[row] = {true, static_cast<double>(c), static_cast<double>(h), kept[i].m};
  }
  int prev = -1;
  std::vector<Row> original = rows;
  for (int row = 0; row < kH; ++row) {
    if (!original[row].on) continue;
    if (prev >= 0) {
      for (int r = prev + 1; r < row; ++r) {
        const double a = static_cast<double>(r - prev) / (row - prev);
        const Row& p = original[prev];
        const Row& q = original[row];
        paint(r, std::lround(p.c + a * (q.c - p.c)), std::lround(p.h + a * (q.h - p.h)),
              p.m + a * (q.m - p.m));
      }
    }
    prev = row;
  }
  for (int row = 0; row < kH - kMaxRows; ++row) {
    e.metric.row(row).setTo(cv::Scalar(NAN));
    e.classes.row(row).setTo(cv::Scalar(4));
  }
  e.labeled = cv::countNonZero(e.classes != 4) > 0;
  if (!e.labeled) e.reason = "path_above_label_rows";
  return e;
}

std::map<int, std::string> ReadReasons(const std::string& frames_csv) {
  std::map<int, std::string> out;
  std::ifstream in(frames_csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const int index = std::stoi(line.substr(0, line.find(',')));
    out[index] = line.substr(line.rfind(',') + 1);
  }
  return out;
}

std::string Flags() {
  return " --start_width_px=" + std::to_string(kStartWidth) +
         " --max_label_rows=" + std::to_string(kMaxRows) + " --progress=false";
}

void CheckDrive(double yaw_rate, bool camera_info) {
  const std::string dir = MakeTempDir(yaw_rate == 0.0 ? "straight" : "curve");
  const std::string bag = dir + "/drive.bag", rig = dir + "/rig.yaml", out = dir + "/out";
  WriteBag(bag, yaw_rate, camera_info);
  ASSERT_TRUE(io::WriteFileAtomic(rig, RigYaml()).ok());
  const auto run =
      RunRoughlabel("label --bag " + bag + " --rig " + rig + " --out " + out + Flags());
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;

  const auto metric = ReferenceMetric();
  const auto reasons = ReadReasons(out + "/frames.csv");
  ASSERT_EQ(reasons.size(), static_cast<size_t>(kFrames));
  int labeled = 0;
  for (int k = 0; k < kFrames; ++k) {
    const Expected e = Reference(k, yaw_rate, metric);
    char name[16];
    std::snprintf(name, sizeof(name), "%06d", k);
    EXPECT_EQ(reasons.at(k), e.reason) << "frame " << k;
    const std::string label_png = out + "/labels_imu/" + name + ".png";
    ASSERT_EQ(io::FileExists(label_png), e.labeled) << "frame " << k;
    if (!e.labeled) continue;
    ++labeled;
    const auto classes = io::ReadImage(label_png);
    ASSERT_TRUE(classes.ok());
    ASSERT_EQ(classes->type(), CV_8UC1);
    EXPECT_EQ(cv::countNonZero(*classes != e.classes), 0) << "frame " << k;
    const auto value = io::ReadImage(out + "/labels_imu_value/" + name + ".tiff");
    ASSERT_TRUE(value.ok());
    ASSERT_EQ(value->type(), CV_32FC1);
    int bad = 0;
    for (int r = 0; r < kH; ++r) {
      for (int c = 0; c < kW; ++c) {
        const float got = value->at<float>(r, c), want = e.metric.at<float>(r, c);
        if (std::isnan(want) != std::isnan(got) ||
            (!std::isnan(want) && std::fabs(got - want) > 1e-4)) {
          ++bad;
        }
      }
    }
    EXPECT_EQ(bad, 0) << "frame " << k;
    const auto speed = io::ReadImage(out + "/velocity_mask/" + name + ".tiff");
    ASSERT_TRUE(speed.ok());
    EXPECT_EQ(cv::countNonZero(*speed), cv::countNonZero(e.classes != 4));
    double lo, hi;
    cv::minMaxLoc(*speed, &lo, &hi);
    EXPECT_NEAR(hi, kSpeed, 1e-4);
    const auto image = io::ReadImage(out + "/images/" + name + ".png");
    ASSERT_TRUE(image.ok());
    EXPECT_EQ(cv::countNonZero(cv::Mat(*image != FrameImage(k)).reshape(1)), 0);
    EXPECT_TRUE(io::FileExists(out + "/overlays/" + name + ".jpg"));
  }
  EXPECT_GE(labeled, 20);
  EXPECT_EQ(reasons.at(kFrames - 1), "no_imu");
  EXPECT_TRUE(io::FileExists(out + "/manifest.json"));
  EXPECT_TRUE(io::FileExists(out + "/path.csv"));
  EXPECT_TRUE(io::FileExists(out + "/plots/imu_signal.png"));
}

TEST(LabelE2E, StraightDriveMatchesFirstPrinciplesPixelByPixel) { CheckDrive(0.0, true); }
TEST(LabelE2E, CurvedDriveMatchesFirstPrinciplesPixelByPixel) { CheckDrive(0.5, true); }
TEST(LabelE2E, CameraFromRigWhenTheBagHasNoCameraInfo) { CheckDrive(0.5, false); }

std::map<std::string, std::string> Checksums(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    out[e.path().string()] = io::FileChecksum(e.path().string()).value();
  }
  return out;
}

TEST(LabelE2E, RerunSkipsFinishedFramesAndGivesIdenticalBytes) {
  const std::string dir = MakeTempDir("rerun");
  const std::string bag = dir + "/drive.bag", rig = dir + "/rig.yaml", out = dir + "/out";
  WriteBag(bag, 0.5, true);
  ASSERT_TRUE(io::WriteFileAtomic(rig, RigYaml()).ok());
  const std::string args = "label --bag " + bag + " --rig " + rig + " --out " + out + Flags();
  ASSERT_EQ(RunRoughlabel(args).exit_code, 0);
  const auto first = Checksums(out);
  // Remove one frame's label: the rerun writes only that file back.
  const std::string victim = out + "/labels_imu/000003.png";
  ASSERT_TRUE(io::FileExists(victim));
  std::filesystem::remove(victim);
  // --timing prints the stages on stderr and changes no byte (the manifest does not name it).
  const auto again = RunRoughlabel(args + " --timing");
  ASSERT_EQ(again.exit_code, 0) << again.stderr_text;
  EXPECT_NE(again.stdout_text.find("already done"), std::string::npos) << again.stdout_text;
  EXPECT_NE(again.stderr_text.find("timing: frames "), std::string::npos) << again.stderr_text;
  EXPECT_EQ(Checksums(out), first);
}

std::vector<std::vector<std::string>> ReadFrames(const std::string& frames_csv) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(frames_csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

TEST(LabelE2E, CalibrationTrajectoryAndIndexSync) {
  const std::string dir = MakeTempDir("inputs");
  const std::string bag = dir + "/drive.bag", rig = dir + "/rig.yaml";
  WriteBag(bag, 0.0, true);
  ASSERT_TRUE(io::WriteFileAtomic(rig, RigYaml()).ok());
  const std::string base = "label --bag " + bag + " --rig " + rig + Flags();
  // Reference run: dead reckoning, stamp sync, offset 0.
  ASSERT_EQ(RunRoughlabel(base + " --out " + dir + "/ref").exit_code, 0);
  const auto ref = ReadFrames(dir + "/ref/frames.csv");
  ASSERT_EQ(ref.size(), static_cast<size_t>(kFrames));
  EXPECT_EQ(ref[2][3], "81");  // 100.4013 -> first IMU stamp >= is sample 81 (100.405)

  // --calibration: its time_offset_s (0.05 s = 10 samples) replaces the rig's.
  std::string cal = RigYaml();
  cal.replace(cal.find("time_offset_s: 0.0"), 18, "time_offset_s: 0.05");
  ASSERT_TRUE(io::WriteFileAtomic(dir + "/cal.yaml", cal).ok());
  ASSERT_EQ(
      RunRoughlabel(base + " --calibration " + dir + "/cal.yaml --out " + dir + "/cal").exit_code,
      0);
  const auto shifted = ReadFrames(dir + "/cal/frames.csv");
  EXPECT_EQ(shifted[2][3], "91");
  EXPECT_EQ(shifted[2][2], "100.451300000");

  // --sync=index: round(k / 5 Hz * 200 Hz) = 40 k, the thesis's eq. 4.2-4.3.
  ASSERT_EQ(RunRoughlabel(base + " --sync=index --sync_camera_rate_hz=5 --out " + dir + "/index")
                .exit_code,
            0);
  const auto indexed = ReadFrames(dir + "/index/frames.csv");
  EXPECT_EQ(indexed[2][3], "80");
  EXPECT_EQ(indexed[7][3], "280");

  // --trajectory: the same straight drive as a CSV at 50 Hz gives the same labels.
  std::ostringstream csv;
  csv << "t,x,y,theta\n" << std::setprecision(17);
  for (int i = 0; i <= 300; ++i) csv << kT0 + i * 0.02 << "," << kSpeed * i * 0.02 << ",0,0\n";
  ASSERT_TRUE(io::WriteFileAtomic(dir + "/traj.csv", csv.str()).ok());
  ASSERT_EQ(
      RunRoughlabel(base + " --trajectory " + dir + "/traj.csv --out " + dir + "/traj").exit_code,
      0);
  for (const char* name : {"000002", "000010", "000020"}) {
    const auto a = io::ReadImage(dir + "/ref/labels_imu/" + name + ".png");
    const auto b = io::ReadImage(dir + "/traj/labels_imu/" + name + ".png");
    ASSERT_TRUE(a.ok() && b.ok()) << name;
    EXPECT_EQ(cv::countNonZero(*a != *b), 0) << name;
  }
  // A trajectory on another clock is an error naming the problem.
  std::ostringstream far;
  far << "t,x,y,theta\n0,0,0,0\n1,1,0,0\n";
  ASSERT_TRUE(io::WriteFileAtomic(dir + "/far.csv", far.str()).ok());
  const auto bad = RunRoughlabel(base + " --trajectory " + dir + "/far.csv --out " + dir + "/far");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.stderr_text.find("same clock"), std::string::npos) << bad.stderr_text;
}

TEST(LabelE2E, RealJackalBagWithoutImages) {
  const std::string out = MakeTempDir("jackal") + "/out";
  const auto run = RunRoughlabel("label --bag " + TestDataPath("jackal_imu_odom.bag") +
                                 " --topic_imu /imu/data --topic_odom "
                                 "/jackal_velocity_controller/odom --no_images --out " +
                                 out);
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  EXPECT_NE(run.stdout_text.find("IMU 3061 samples"), std::string::npos) << run.stdout_text;
  std::ifstream metric(out + "/metric.csv");
  int lines = 0;
  for (std::string line; std::getline(metric, line);) ++lines;
  EXPECT_EQ(lines, 3062);
  const auto plot = io::ReadImage(out + "/plots/imu_signal.png");
  ASSERT_TRUE(plot.ok());
  EXPECT_GT(plot->rows, 500);
  EXPECT_TRUE(io::FileExists(out + "/plots/path.png"));
  EXPECT_FALSE(io::FileExists(out + "/frames.csv"));
}

TEST(LabelE2E, BadInputsFailWithAReason) {
  const std::string dir = MakeTempDir("bad");
  auto r = RunRoughlabel("label --bag " + dir + "/missing.bag --rig x --out " + dir + "/o");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("roughlabel label: "), std::string::npos);
  EXPECT_NE(r.stderr_text.find("missing.bag"), std::string::npos) << r.stderr_text;
  r = RunRoughlabel("label --bag " + TestDataPath("jackal_imu_odom.bag") + " --out " + dir + "/o");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("--rig"), std::string::npos) << r.stderr_text;
  r = RunRoughlabel("label --bag " + TestDataPath("jackal_imu_odom.bag") +
                    " --no_images --imu_filter=median --out " + dir + "/o");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("--imu_filter"), std::string::npos) << r.stderr_text;
  // A rig whose image topic is not in the bag.
  ASSERT_TRUE(io::WriteFileAtomic(dir + "/rig.yaml", RigYaml()).ok());
  r = RunRoughlabel("label --bag " + TestDataPath("jackal_imu_odom.bag") + " --rig " + dir +
                    "/rig.yaml --topic_odom /jackal_velocity_controller/odom --out " + dir + "/o");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("/camera/left/image_rect_color"), std::string::npos)
      << r.stderr_text;
  // Images whose size disagrees with CameraInfo.
  WriteBag(dir + "/wrong_size.bag", 0.0, true, /*info_width_delta=*/10);
  r = RunRoughlabel("label --bag " + dir + "/wrong_size.bag --rig " + dir + "/rig.yaml --out " +
                    dir + "/o2");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("but CameraInfo on /camera/left/camera_info says"),
            std::string::npos)
      << r.stderr_text;
}

}  // namespace
}  // namespace roughlabel
