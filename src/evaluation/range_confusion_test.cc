#include "roughlabel/evaluation/range_confusion.h"

#include <gtest/gtest.h>

#include <limits>

namespace roughlabel::evaluation {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

TEST(RangeConfusionTest, SplitsPixelsByTheRangeOfTheirGroundPoint) {
  // One row of 7 pixels, 4 classes (4 = no information):
  //   pixel   0    1    2    3    4    5    6
  //   range   2    4    7    12   25   NaN  3
  //   gt      0    1    1    2    3    0    4 (ignored)
  //   pred    0    0    1    4    3    1    2
  const cv::Mat gt = (cv::Mat_<uint8_t>(1, 7) << 0, 1, 1, 2, 3, 0, 4);
  const cv::Mat pred = (cv::Mat_<uint8_t>(1, 7) << 0, 0, 1, 4, 3, 1, 2);
  const cv::Mat range = (cv::Mat_<float>(1, 7) << 2.f, 4.f, 7.f, 12.f, 25.f, kNaN, 3.f);
  ConfusionOptions options;
  RangeConfusion bins = MakeRangeConfusion(4);
  ASSERT_TRUE(AccumulateConfusionByRange(gt, pred, range, options, &bins).ok());
  // 0-5 m: pixels 0 (0 -> 0) and 1 (1 -> 0); pixel 6 is ignored.
  EXPECT_EQ(bins[0].Total(), 2);
  EXPECT_EQ(bins[0].count(0, 0), 1);
  EXPECT_EQ(bins[0].count(1, 0), 1);
  // 5-10 m: pixel 2 right.
  EXPECT_EQ(bins[1].Total(), 1);
  EXPECT_EQ(bins[1].count(1, 1), 1);
  // 10-20 m: pixel 3 unpredicted counts as wrong by default.
  EXPECT_EQ(bins[2].Total(), 1);
  EXPECT_EQ(bins[2].unpredicted(2), 1);
  // >20 m: pixel 4 right. Pixel 5 has no range: in no bin.
  EXPECT_EQ(bins[3].Total(), 1);
  EXPECT_EQ(bins[3].count(3, 3), 1);

  // skip_unpredicted leaves pixel 3 out.
  options.skip_unpredicted = true;
  RangeConfusion skipped = MakeRangeConfusion(4);
  ASSERT_TRUE(AccumulateConfusionByRange(gt, pred, range, options, &skipped).ok());
  EXPECT_EQ(skipped[2].Total(), 0);
  EXPECT_EQ(skipped[0].Total(), 2);
}

TEST(RangeConfusionTest, AccumulatesOverImages) {
  const cv::Mat gt = (cv::Mat_<uint8_t>(1, 2) << 0, 1);
  const cv::Mat range = (cv::Mat_<float>(1, 2) << 1.f, 30.f);
  RangeConfusion bins = MakeRangeConfusion(4);
  ASSERT_TRUE(AccumulateConfusionByRange(gt, gt, range, {}, &bins).ok());
  ASSERT_TRUE(AccumulateConfusionByRange(gt, gt, range, {}, &bins).ok());
  EXPECT_EQ(bins[0].count(0, 0), 2);
  EXPECT_EQ(bins[3].count(1, 1), 2);
}

TEST(RangeConfusionTest, RefusesBadImages) {
  const cv::Mat gt(2, 3, CV_8UC1, cv::Scalar(0));
  RangeConfusion bins = MakeRangeConfusion(4);
  const Status wrong_type =
      AccumulateConfusionByRange(gt, gt, cv::Mat(2, 3, CV_8UC1, cv::Scalar(1)), {}, &bins);
  EXPECT_FALSE(wrong_type.ok());
  EXPECT_NE(wrong_type.message().find("CV_32FC1"), std::string::npos);
  const Status wrong_size =
      AccumulateConfusionByRange(gt, gt, cv::Mat(3, 3, CV_32FC1, cv::Scalar(1)), {}, &bins);
  EXPECT_FALSE(wrong_size.ok());
  EXPECT_NE(wrong_size.message().find("3x3"), std::string::npos);
  // A ground-truth value outside the classes is refused as by AccumulateConfusion.
  const cv::Mat bad = (cv::Mat_<uint8_t>(1, 1) << 9);
  EXPECT_FALSE(
      AccumulateConfusionByRange(bad, bad, cv::Mat(1, 1, CV_32FC1, cv::Scalar(1)), {}, &bins).ok());
}

}  // namespace
}  // namespace roughlabel::evaluation
