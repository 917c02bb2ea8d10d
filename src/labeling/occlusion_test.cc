#include "roughlabel/labeling/occlusion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace roughlabel::labeling {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(OcclusionTest, ToleranceHandWorked) {
  const OcclusionOptions o;                              // 0.5 m, 0.0036 / m, 0.3
  EXPECT_DOUBLE_EQ(OcclusionTolerance(1.0, o), 0.5);     // 0.0036, 0.3 < 0.5
  EXPECT_DOUBLE_EQ(OcclusionTolerance(5.0, o), 1.5);     // 0.09 < 0.5 < 0.3 * 5
  EXPECT_DOUBLE_EQ(OcclusionTolerance(100.0, o), 36.0);  // 0.0036 * 1e4 > 0.3 * 100
  OcclusionOptions no_fraction;
  no_fraction.tolerance_fraction = 0.0;
  EXPECT_DOUBLE_EQ(OcclusionTolerance(5.0, no_fraction), 0.5);
  EXPECT_DOUBLE_EQ(OcclusionTolerance(20.0, no_fraction), 0.0036 * 400);  // 1.44 m
}

TEST(OcclusionTest, IsOccludedHandWorked) {
  OcclusionOptions o;
  EXPECT_TRUE(IsOccluded(3.4, 5.0, o));    // 3.4 < 5 - 1.5
  EXPECT_FALSE(IsOccluded(3.6, 5.0, o));   // within the tolerance
  EXPECT_FALSE(IsOccluded(7.0, 5.0, o));   // farther: the path point is not hidden
  EXPECT_FALSE(IsOccluded(kNaN, 5.0, o));  // no depth: keep the label
  EXPECT_FALSE(IsOccluded(0.0, 5.0, o));   // 0 = invalid depth
  EXPECT_FALSE(IsOccluded(1.0, kNaN, o));  // unknown path range
  o.tolerance_fraction = 0.0;
  EXPECT_TRUE(IsOccluded(18.5, 20.0, o));  // 18.5 < 20 - 1.44 = 18.56
  EXPECT_FALSE(IsOccluded(18.6, 20.0, o));
}

TEST(OcclusionTest, LabelRowsCarriesTheRangeAndInterpolatesInverseRange) {
  LabelerOptions options;
  options.width = 9;
  options.height = 20;
  options.start_width_px = 5;  // h0 = 2
  options.shrink_px_per_point = 0;
  options.max_label_rows = 0;
  // Row 14 painted from z = 4 m, row 12 from z = 8 m; gap row 13: 1/z = (1/4 + 1/8) / 2.
  const LabelResult r = LabelRows({{4.0, 14.0, 1.0, 4.0}, {4.0, 12.0, 2.0, 8.0}}, options);
  EXPECT_DOUBLE_EQ(r.rows[14].range_m, 4.0);
  EXPECT_DOUBLE_EQ(r.rows[12].range_m, 8.0);
  EXPECT_NEAR(r.rows[13].range_m, 1.0 / 0.1875, 1e-12);  // 5.333 m
  EXPECT_TRUE(std::isnan(r.rows[5].range_m));
}

// A 5 x 4 image whose one point paints a whole row: h0 = 2, columns 0..4.
LabelerOptions FiveByFour() {
  LabelerOptions options;
  options.width = 5;
  options.height = 4;
  options.start_width_px = 5;
  options.max_label_rows = 0;
  return options;
}

TEST(OcclusionTest, ClearOccludedPixelsHandWorked) {
  const LabelerOptions options = FiveByFour();
  // One point on row 3 at z = 6 m: tolerance max(0.5, 0.0036 * 36, 0.3 * 6) = 1.8 m.
  LabelResult r = LabelRows({{2.0, 3.0, 10.0, 6.0}}, options);
  ASSERT_EQ(r.labeled_pixels, 5);
  cv::Mat depth(4, 5, CV_32FC1, cv::Scalar(6.0f));
  depth.at<float>(3, 0) = 4.3f;                                     // within 1.8 m: kept
  depth.at<float>(3, 1) = 4.1f;                                     // a rock in front: cleared
  depth.at<float>(3, 2) = std::numeric_limits<float>::quiet_NaN();  // no depth: kept
  depth.at<float>(3, 3) = 2.0f;                                     // a crest: cleared
  const int cleared = ClearOccludedPixels(depth, OcclusionOptions{}, 4, &r);
  EXPECT_EQ(cleared, 2);
  EXPECT_EQ(r.labeled_pixels, 3);
  EXPECT_TRUE(std::isnan(r.metric.at<float>(3, 1)));
  EXPECT_TRUE(std::isnan(r.metric.at<float>(3, 3)));
  EXPECT_EQ(r.classes.at<uint8_t>(3, 1), 4);
  EXPECT_EQ(r.classes.at<uint8_t>(3, 3), 4);
  EXPECT_FLOAT_EQ(r.metric.at<float>(3, 0), 10.0f);
  EXPECT_FLOAT_EQ(r.metric.at<float>(3, 2), 10.0f);
  EXPECT_NE(r.classes.at<uint8_t>(3, 4), 4);
}

TEST(OcclusionTest, ClearedPixelsLoseTheirTime) {
  LabelerOptions options = FiveByFour();
  options.record_time = true;
  LabelPoint p{2.0, 3.0, 10.0, 6.0};
  p.time_s = 0.75;
  LabelResult r = LabelRows({p}, options);
  cv::Mat depth(4, 5, CV_32FC1, cv::Scalar(6.0f));
  depth.at<float>(3, 3) = 2.0f;  // a crest: cleared
  EXPECT_EQ(ClearOccludedPixels(depth, OcclusionOptions{}, 4, &r), 1);
  EXPECT_TRUE(std::isnan(r.time_s.at<double>(3, 3)));
  EXPECT_DOUBLE_EQ(r.time_s.at<double>(3, 2), 0.75);
}

TEST(OcclusionTest, ComparesEachPixelWithThePointThatPaintedIt) {
  // Where the path turns, two points share row 3: z = 6 m paints columns 0..4 (h 2), then
  // z = 9 m overwrites 1..3 (h 1). Depth 6 m everywhere: columns 1..3 are 3 m short of 9 m
  // (tolerance max(0.5, 0.29, 2.7) = 2.7 m): occluded; columns 0 and 4 match their own point.
  LabelerOptions options;
  options.width = 5;
  options.height = 4;
  options.start_width_px = 5;
  options.shrink_px_per_point = 1;
  options.max_label_rows = 0;
  LabelResult r = LabelRows({{2.0, 3.0, 10.0, 6.0}, {2.0, 3.0, 10.0, 9.0}}, options);
  EXPECT_FLOAT_EQ(r.range_m.at<float>(3, 0), 6.0f);
  EXPECT_FLOAT_EQ(r.range_m.at<float>(3, 2), 9.0f);
  EXPECT_DOUBLE_EQ(r.rows[3].range_m, 9.0);  // the row's last point
  EXPECT_TRUE(std::isnan(r.range_m.at<float>(2, 2)));
  const cv::Mat depth(4, 5, CV_32FC1, cv::Scalar(6.0f));
  EXPECT_EQ(ClearOccludedPixels(depth, OcclusionOptions{}, 4, &r), 3);
  EXPECT_FALSE(std::isnan(r.metric.at<float>(3, 0)));
  EXPECT_FALSE(std::isnan(r.metric.at<float>(3, 4)));
  EXPECT_TRUE(std::isnan(r.metric.at<float>(3, 2)));
}

}  // namespace
}  // namespace roughlabel::labeling
