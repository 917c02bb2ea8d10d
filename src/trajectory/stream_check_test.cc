#include "roughlabel/trajectory/stream_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace roughlabel::trajectory {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<ImuSample> Imu(int n, double dt) {
  std::vector<ImuSample> imu(n);
  for (int i = 0; i < n; ++i) {
    imu[i].t_s = 10.0 + i * dt;
    imu[i].accel_mps2 = Eigen::Vector3d(0, 0, 9.81);
  }
  return imu;
}

bool Contains(const Status& s, const std::string& text) {
  return s.message().find(text) != std::string::npos;
}

TEST(StreamCheck, DropsNonFiniteImuSamplesAndCountsThem) {
  auto imu = Imu(10, 0.01);
  imu[3].accel_mps2.y() = kNaN;
  imu[7].gyro_radps.z() = kInf;
  const StreamHealth h = DropNonFiniteImu(&imu);
  EXPECT_EQ(h.samples_read, 10);
  EXPECT_EQ(h.non_finite_dropped, 2);
  ASSERT_EQ(imu.size(), 8u);
  EXPECT_DOUBLE_EQ(imu[3].t_s, 10.04);  // order kept, sample 3 gone
  // Gaps after dropping: 10.02 -> 10.04 and 10.06 -> 10.08 are 0.02 s; the first one wins.
  EXPECT_NEAR(h.largest_gap_s, 0.02, 1e-12);
  EXPECT_DOUBLE_EQ(h.largest_gap_start_s, 10.02);
  EXPECT_DOUBLE_EQ(h.first_s, 10.0);
  EXPECT_DOUBLE_EQ(h.last_s, 10.09);
}

TEST(StreamCheck, DropsNonFiniteSpeedYawRateAndStamps) {
  std::vector<SpeedSample> v = {
      {0.0, 1.0, 0.0}, {0.1, kNaN, 0.0}, {0.2, 1.0, -kInf}, {kNaN, 1.0, 0.0}, {0.4, 2.0, 0.1}};
  const StreamHealth h = DropNonFiniteSpeed(&v);
  EXPECT_EQ(h.non_finite_dropped, 3);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_DOUBLE_EQ(v[1].speed_mps, 2.0);
  EXPECT_NEAR(h.largest_gap_s, 0.4, 1e-12);

  std::vector<double> stamps = {1.0, kInf, 2.0};
  EXPECT_EQ(DropNonFiniteStamps(&stamps).non_finite_dropped, 1);
  EXPECT_EQ(stamps.size(), 2u);
}

TEST(StreamCheck, OneBadSampleInAHundredIsAcceptedTwoAreRefused) {
  const StreamCheckOptions o;  // 1 %
  auto imu = Imu(100, 0.005);
  imu[50].accel_mps2.z() = kNaN;
  StreamHealth h = DropNonFiniteImu(&imu);
  EXPECT_TRUE(CheckStreamHealth(h, "IMU", true, o).ok());
  imu = Imu(100, 0.005);
  imu[10].accel_mps2.z() = kNaN;
  imu[20].gyro_radps.x() = kNaN;
  h = DropNonFiniteImu(&imu);
  const Status s = CheckStreamHealth(h, "IMU topic /imu", true, o);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Contains(s, "IMU topic /imu has 2 of 100 samples with a NaN")) << s.message();
}

TEST(StreamCheck, RefusesAGapLongerThanTheBoundOnlyWhenAsked) {
  auto imu = Imu(10, 0.01);
  for (int i = 5; i < 10; ++i) imu[i].t_s += 3600.0;  // an hour's jump after 10.04
  const StreamHealth h = DropNonFiniteImu(&imu);
  EXPECT_NEAR(h.largest_gap_s, 3600.01, 1e-6);
  const Status s = CheckStreamHealth(h, "IMU", true, StreamCheckOptions());
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Contains(s, "jumps by 3600.01 s after stamp 10.04 s")) << s.message();
  EXPECT_TRUE(Contains(s, "rosbag filter")) << s.message();
  EXPECT_TRUE(CheckStreamHealth(h, "camera", false, StreamCheckOptions()).ok());
  StreamCheckOptions loose;
  loose.max_gap_s = 4000.0;
  EXPECT_TRUE(CheckStreamHealth(h, "IMU", true, loose).ok());
}

TEST(StreamCheck, RefusesStampsThatDoNotAdvanceOrGoBackwards) {
  auto imu = Imu(10, 0.0);  // all identical: 9 of 9 steps are duplicates
  StreamHealth h = DropNonFiniteImu(&imu);
  EXPECT_EQ(h.duplicate_stamps, 9);
  Status s = CheckStreamHealth(h, "IMU", true, StreamCheckOptions());
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Contains(s, "do not advance")) << s.message();
  imu = Imu(20, 0.01);
  imu[10].t_s = imu[9].t_s;  // one duplicate in 19 steps: 5 %, under 10 %
  h = DropNonFiniteImu(&imu);
  EXPECT_EQ(h.duplicate_stamps, 1);
  EXPECT_TRUE(CheckStreamHealth(h, "IMU", true, StreamCheckOptions()).ok());

  imu = Imu(5, 0.01);
  imu[3].t_s = 9.0;
  h = DropNonFiniteImu(&imu);
  EXPECT_EQ(h.backwards_stamps, 1);
  s = CheckStreamHealth(h, "IMU", true, StreamCheckOptions());
  EXPECT_TRUE(Contains(s, "go backwards")) << s.message();
}

TEST(StreamCheck, OptionsCheck) {
  EXPECT_TRUE(StreamCheckOptions().Check().ok());
  StreamCheckOptions o;
  o.max_gap_s = kNaN;
  EXPECT_NE(o.Check().message().find("`max_gap_s`"), std::string::npos);
  o = StreamCheckOptions();
  o.max_non_finite_fraction = 2.0;
  EXPECT_FALSE(o.Check().ok());
  o = StreamCheckOptions();
  o.max_duplicate_fraction = kNaN;
  EXPECT_FALSE(o.Check().ok());
}

}  // namespace
}  // namespace roughlabel::trajectory
