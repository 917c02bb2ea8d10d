#include "roughlabel/labeling/frame_labeler.h"

#include <gtest/gtest.h>

#include <cmath>

#include "roughlabel/core/rig.h"
#include "test_camera.h"

namespace roughlabel::labeling {
namespace {

using testing::ForwardCamera;
using testing::kCamera;

// Straight ahead, 0.5 m per sample: samples 0..7 (x < 3.68 m) are below the image, sample 8
// (x = 4 m) is the first in view at v = 522, sample 100 (50 m) at v = 292.
struct Drive {
  Path path;
  std::vector<double> metric, speed;
};

Drive Straight(double speed_mps, double direction = 1.0) {
  Drive d;
  for (int j = 0; j <= 100; ++j) {
    d.path.push_back({j * 0.1, direction * j * 0.5, 0.0, 0.0});
    d.metric.push_back(1.5);
    d.speed.push_back(j < 8 ? 0.0 : speed_mps);  // out-of-view samples never count
  }
  return d;
}

FrameLabel Label(const Drive& d, int start, int max_label_rows = 300) {
  FrameLabelerOptions o;
  o.labeler.max_label_rows = max_label_rows;
  o.labeler.width = 1;  // replaced by the camera's size
  o.labeler.height = 1;
  return LabelFrame(d.path, d.metric, d.speed, start, ForwardCamera(), kCamera, o);
}

TEST(LabelFrame, LabeledFrame) {
  const FrameLabel f = Label(Straight(2.0), 0);
  EXPECT_TRUE(f.labeled());
  EXPECT_EQ(f.reason, "");
  ASSERT_EQ(f.projected.size(), 93u);  // samples 8..100
  EXPECT_EQ(f.projected.front().path_index, 8);
  EXPECT_DOUBLE_EQ(f.mean_speed_mps, 2.0);  // over the used points only (0 before sample 8)
  EXPECT_GT(f.labeled_pixels, 0);
  EXPECT_EQ(f.labeled_pixels, f.labels.labeled_pixels);
  ASSERT_EQ(f.labels.metric.size(), cv::Size(1024, 544));
  EXPECT_FLOAT_EQ(f.labels.metric.at<float>(522, 512), 1.5f);
  EXPECT_TRUE(std::isnan(f.labels.metric.at<float>(200, 512)));  // above the 300 label rows
}

TEST(LabelFrame, RecordsTheTimeAfterTheStartSample) {
  FrameLabelerOptions o;
  o.labeler.record_time = true;
  const Drive d = Straight(2.0);
  const FrameLabel f = LabelFrame(d.path, d.metric, d.speed, 2, ForwardCamera(), kCamera, o);
  ASSERT_TRUE(f.labeled());
  ASSERT_EQ(f.labels.time_s.type(), CV_64FC1);
  // From sample 2 (t = 0.2 s, x = 1 m), sample 10 (t = 1.0 s) is 4 m ahead and paints row 522.
  EXPECT_NEAR(f.labels.time_s.at<double>(522, 512), 0.8, 1e-12);
  EXPECT_TRUE(std::isnan(f.labels.time_s.at<double>(200, 512)));
  EXPECT_TRUE(Label(d, 2).labels.time_s.empty());  // not asked for
}

TEST(LabelFrame, NoImuWithoutAStartIndex) {
  const FrameLabel f = Label(Straight(2.0), -1);
  EXPECT_EQ(f.reason, kReasonNoImu);
  EXPECT_TRUE(f.projected.empty());
  EXPECT_TRUE(std::isnan(f.mean_speed_mps));
  EXPECT_EQ(f.labeled_pixels, 0);
}

TEST(LabelFrame, PathBehindTheCameraIsNotInViewOrStopped) {
  // Reversing: every sample is behind the camera.
  Drive d = Straight(2.0, -1.0);
  d.speed.assign(d.speed.size(), 1.0);
  FrameLabel f = Label(d, 0);
  EXPECT_EQ(f.reason, kReasonPathNotInView);
  EXPECT_TRUE(f.projected.empty());
  EXPECT_TRUE(std::isnan(f.mean_speed_mps));
  // The same at a start-sample speed below min_speed_mps (0.3): the robot stands still.
  d.speed[0] = 0.29;
  f = Label(d, 0);
  EXPECT_EQ(f.reason, kReasonRobotStopped);
  EXPECT_TRUE(std::isnan(f.mean_speed_mps));
}

TEST(LabelFrame, PathAboveTheLabelRows) {
  // Only rows >= 534 keep labels; the nearest point in view is at row 522.
  const FrameLabel f = Label(Straight(2.0), 0, /*max_label_rows=*/10);
  EXPECT_EQ(f.reason, kReasonPathAboveLabelRows);
  EXPECT_FALSE(f.projected.empty());
  EXPECT_EQ(f.labeled_pixels, 0);
  EXPECT_EQ(f.mean_speed_mps, 0.0);  // no used point
}

TEST(LabelFrame, SlowOverTheLabeledPathIsStopped) {
  const FrameLabel f = Label(Straight(0.2), 0);
  EXPECT_EQ(f.reason, kReasonRobotStopped);
  EXPECT_GT(f.labeled_pixels, 0);
  EXPECT_NEAR(f.mean_speed_mps, 0.2, 1e-12);
}

}  // namespace
}  // namespace roughlabel::labeling

namespace roughlabel::labeling {
namespace {

TEST(FrameLabelerOptionsTest, CheckNamesTheField) {
  FrameLabelerOptions o;
  EXPECT_TRUE(o.Check().ok());
  o.min_speed_mps = -1;
  EXPECT_EQ(o.Check().message(), "`min_speed_mps` must be in [0, 100] m/s (got -1)");
  o = FrameLabelerOptions();
  o.labeler.start_width_px = 0;
  EXPECT_EQ(o.Check().message().substr(0, 26), "`labeler.start_width_px` m");
}

}  // namespace
}  // namespace roughlabel::labeling
