#include "roughlabel/evaluation/footprint.h"

#include <gtest/gtest.h>

#include <limits>

namespace roughlabel::evaluation {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(FootprintMetricsTest, BinsHaveInclusiveLowerEdges) {
  EXPECT_EQ(FootprintBin(0.0), 0);
  EXPECT_EQ(FootprintBin(4.999), 0);
  EXPECT_EQ(FootprintBin(5.0), 1);
  EXPECT_EQ(FootprintBin(10.0), 2);
  EXPECT_EQ(FootprintBin(19.9), 2);
  EXPECT_EQ(FootprintBin(20.0), 3);
  EXPECT_EQ(FootprintBin(300.0), 3);
  EXPECT_EQ(FootprintBin(kNaN), -1);
  EXPECT_EQ(FootprintBin(-1.0), -1);
  EXPECT_EQ(FootprintBinName(3), ">20");
}

TEST(FootprintMetricsTest, PrecisionAndRecallHandWorked) {
  // One row of 6 pixels, half width 0.7 m:
  //   pixel      0     1     2     3     4     5
  //   distance   0.2   0.7   1.5   inf   0.1   NaN (sky)
  //   range      3     3     3     8     12    NaN
  //   label      yes   no    yes   yes   no    yes
  cv::Mat distance = (cv::Mat_<float>(1, 6) << 0.2f, 0.7f, 1.5f, kInf, 0.1f, kNaN);
  cv::Mat range = (cv::Mat_<float>(1, 6) << 3.f, 3.f, 3.f, 8.f, 12.f, kNaN);
  cv::Mat label = (cv::Mat_<float>(1, 6) << 1.f, kNaN, 2.f, 0.5f, kNaN, 3.f);
  FootprintCounts counts;
  ASSERT_TRUE(AccumulateFootprint(label, distance, range, 0.7, &counts).ok());
  // 0-5 m: labeled {0, 2}, on path {0}; driven {0, 1} (0.7 <= 0.7), labeled {0}.
  EXPECT_EQ(counts.bins[0].labeled, 2);
  EXPECT_EQ(counts.bins[0].labeled_on_path, 1);
  EXPECT_EQ(counts.bins[0].driven, 2);
  EXPECT_EQ(counts.bins[0].driven_labeled, 1);
  EXPECT_DOUBLE_EQ(*counts.bins[0].precision(), 0.5);
  EXPECT_DOUBLE_EQ(*counts.bins[0].recall(), 0.5);
  // 5-10 m: pixel 3 labeled off the path (inf), nothing driven.
  EXPECT_DOUBLE_EQ(*counts.bins[1].precision(), 0.0);
  EXPECT_FALSE(counts.bins[1].recall().has_value());
  // 10-20 m: pixel 4 driven, unlabeled.
  EXPECT_FALSE(counts.bins[2].precision().has_value());
  EXPECT_DOUBLE_EQ(*counts.bins[2].recall(), 0.0);
  // Pixel 5: labeled, no truth.
  EXPECT_EQ(counts.labeled_unscored, 1);
  const FootprintCell all = counts.All();
  EXPECT_DOUBLE_EQ(*all.precision(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(*all.recall(), 1.0 / 3.0);
  EXPECT_EQ(counts.images, 1);
}

TEST(FootprintMetricsTest, SizeMismatchIsAnError) {
  FootprintCounts counts;
  const Status s = AccumulateFootprint(cv::Mat(2, 2, CV_32FC1), cv::Mat(3, 2, CV_32FC1),
                                       cv::Mat(3, 2, CV_32FC1), 0.7, &counts);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("differ in size"), std::string::npos);
}

}  // namespace
}  // namespace roughlabel::evaluation
