#include "roughlabel/labeling/perspective_labeler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace roughlabel::labeling {
namespace {

LabelerOptions Options() {
  LabelerOptions o;
  o.width = 1024;
  o.height = 544;
  return o;
}

int Class(const LabelResult& r, int row, int col) { return r.classes.at<uint8_t>(row, col); }

TEST(PerspectiveLabeler, StraightPathOneRowPerPoint) {
  std::vector<LabelPoint> pts;
  for (int i = 0; i <= 20; ++i) pts.push_back({500.0, 500.0 - i, i < 10 ? 5.0 : 12.0});
  const LabelResult r = LabelRows(pts, Options());
  // Point i: row 500 - i, columns 138 + i .. 862 - i.
  for (int i = 0; i <= 20; ++i) {
    const int row = 500 - i, want = i < 10 ? 0 : 1;
    EXPECT_EQ(Class(r, row, 138 + i), want) << i;
    EXPECT_EQ(Class(r, row, 862 - i), want) << i;
    EXPECT_EQ(Class(r, row, 137 + i), 4) << i;
    EXPECT_EQ(Class(r, row, 863 - i), 4) << i;
    EXPECT_FLOAT_EQ(r.metric.at<float>(row, 500), i < 10 ? 5.0f : 12.0f);
  }
  EXPECT_EQ(Class(r, 501, 500), 4);
  EXPECT_EQ(Class(r, 479, 500), 4);
  int expected = 0;
  for (int i = 0; i <= 20; ++i) expected += 725 - 2 * i;
  EXPECT_EQ(r.labeled_pixels, expected);
  EXPECT_EQ(r.used_points.size(), 21u);
  EXPECT_TRUE(std::isnan(r.metric.at<float>(0, 0)));
}

TEST(PerspectiveLabeler, SparseNearRowsAreInterpolated) {
  // Row 540 (centre 500, h 362, m 0) then row 530 (centre 510, h 361, m 20).
  const std::vector<LabelPoint> pts = {{500.2, 539.6, 0.0}, {509.8, 530.4, 20.0}};
  const LabelResult r = LabelRows(pts, Options());
  for (int row = 531; row <= 539; ++row) {
    const double alpha = (row - 530) / 10.0;  // 0 at row 530, 1 at row 540
    const double centre = 510 + alpha * (500 - 510);
    const double half = 361 + alpha * (362 - 361);
    const double metric = 20 + alpha * (0 - 20);
    const long lo = std::lround(centre) - std::lround(half);
    const long hi = std::lround(centre) + std::lround(half);
    const int want = static_cast<int>(std::lround(metric)) / 9;
    EXPECT_EQ(Class(r, row, lo), want) << row;
    EXPECT_EQ(Class(r, row, hi), want) << row;
    EXPECT_EQ(Class(r, row, lo - 1), 4) << row;
    EXPECT_EQ(Class(r, row, hi + 1), 4) << row;
    EXPECT_NEAR(r.metric.at<float>(row, 505), metric, 1e-5);
    EXPECT_TRUE(r.rows[row].interpolated);
  }
  // Row 535: centre 505, half 361.5 -> 362 (lround), metric 10 -> class 1.
  EXPECT_EQ(Class(r, 535, 143), 1);
  EXPECT_EQ(Class(r, 535, 142), 4);
  EXPECT_EQ(Class(r, 535, 867), 1);
  EXPECT_EQ(Class(r, 535, 868), 4);
  // Nothing below the first row nor above the last.
  EXPECT_EQ(Class(r, 541, 500), 4);
  EXPECT_EQ(Class(r, 529, 510), 4);
  LabelerOptions no_fill = Options();
  no_fill.fill_gaps = false;
  EXPECT_EQ(LabelRows(pts, no_fill).labeled_pixels, 725 + 723);
}

TEST(PerspectiveLabeler, CurvingPathMovesTheCentre) {
  std::vector<LabelPoint> pts;
  for (int i = 0; i < 50; ++i) pts.push_back({400.0 + 0.02 * i * i, 540.0 - i, 30.0});
  const LabelResult r = LabelRows(pts, Options());
  for (int i : {0, 10, 25, 49}) {
    const long c = std::lround(400.0 + 0.02 * i * i);
    const long h = 362 - i;
    EXPECT_EQ(Class(r, 540 - i, std::max(0L, c - h)), 3) << i;
    EXPECT_EQ(Class(r, 540 - i, c + h), 3) << i;
    EXPECT_EQ(Class(r, 540 - i, c + h + 1), 4) << i;
    if (c - h - 1 >= 0) {
      EXPECT_EQ(Class(r, 540 - i, c - h - 1), 4) << i;
    }
  }
}

TEST(PerspectiveLabeler, LeavingSidewaysIsClippedToTheImage) {
  const std::vector<LabelPoint> pts = {{1000.0, 540.0, 0.0}, {1020.0, 539.0, 0.0}};
  const LabelResult r = LabelRows(pts, Options());
  EXPECT_EQ(Class(r, 540, 1023), 0);
  EXPECT_EQ(Class(r, 540, 638), 0);
  EXPECT_EQ(Class(r, 540, 637), 4);
  EXPECT_EQ(r.labeled_pixels, (1023 - 638 + 1) + (1023 - (1020 - 361) + 1));
}

TEST(PerspectiveLabeler, WalkStartsAtTheBottomMostPoint) {
  // The first point (row 400) comes before the bottom-most one (row 500) in path order.
  const std::vector<LabelPoint> pts = {{500.0, 400.0, 0.0}, {500.0, 500.0, 0.0}, {500, 499, 0}};
  const LabelResult r = LabelRows(pts, Options());
  EXPECT_EQ(Class(r, 400, 500), 4);
  EXPECT_EQ(Class(r, 500, 138), 0);
  EXPECT_EQ(Class(r, 499, 139), 0);
  EXPECT_EQ(Class(r, 499, 138), 4);
  EXPECT_EQ(r.used_points, (std::vector<int>{1, 2}));
}

TEST(PerspectiveLabeler, WalkStopsWhenTheHalfWidthIsNegative) {
  LabelerOptions o = Options();
  o.start_width_px = 5;  // h0 = 2
  o.fill_gaps = false;
  std::vector<LabelPoint> pts;
  for (int i = 0; i < 6; ++i) pts.push_back({100.0, 540.0 - 2 * i, 0.0});
  const LabelResult r = LabelRows(pts, o);
  EXPECT_EQ(r.labeled_pixels, 5 + 3 + 1);  // h = 2, 1, 0, then -1 stops
  EXPECT_EQ(r.used_points.size(), 3u);
  o.shrink_px_per_point = 2;
  EXPECT_EQ(LabelRows(pts, o).labeled_pixels, 5 + 1);
}

TEST(PerspectiveLabeler, MetricFootprintPaintsEachPointsOwnWidth) {
  // 500 points, more than the thesis's 363: the metric walk takes all of them; point i has
  // half-width 100 - i / 5 px (rounded), point 3 has none and paints nothing.
  std::vector<LabelPoint> pts;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 500; ++i) {
    pts.push_back({500.0, 520.0 - i, 5.0, nan, i == 3 ? nan : 100.0 - i / 5.0});
  }
  LabelerOptions o = Options();
  o.footprint = Footprint::kMetric;
  o.max_label_rows = 0;
  o.fill_gaps = false;
  const LabelResult r = LabelRows(pts, o);
  // Row 520 - i: columns 500 - h .. 500 + h with h = round(100 - i / 5).
  for (int i : {0, 1, 7, 250, 499}) {
    const int row = 520 - i, h = static_cast<int>(std::lround(100.0 - i / 5.0));
    EXPECT_EQ(Class(r, row, 500 - h), 0) << i;
    EXPECT_EQ(Class(r, row, 500 + h), 0) << i;
    EXPECT_EQ(Class(r, row, 499 - h), 4) << i;
    EXPECT_EQ(Class(r, row, 501 + h), 4) << i;
  }
  EXPECT_EQ(Class(r, 517, 500), 4);  // point 3
  EXPECT_EQ(r.used_points.size(), 499u);
  int expected = 0;
  for (int i = 0; i < 500; ++i) {
    if (i != 3) expected += 2 * static_cast<int>(std::lround(100.0 - i / 5.0)) + 1;
  }
  EXPECT_EQ(r.labeled_pixels, expected);
  // The thesis's rule on the same points (point 3 too): 363 walked, 725 px at the bottom;
  // the bottom 300 rows (>= 244) keep rows 520..244, points 0..276.
  const LabelResult thesis = LabelRows(pts, Options());
  EXPECT_EQ(thesis.used_points.size(), 277u);
  EXPECT_EQ(Class(thesis, 520, 500 - 362), 0);
}

TEST(PerspectiveLabeler, FootprintNames) {
  EXPECT_EQ(*ParseFootprint("thesis"), Footprint::kThesis);
  EXPECT_EQ(FootprintName(*ParseFootprint("metric")), "metric");
  EXPECT_EQ(ParseFootprint("wide").status().message(),
            "unknown --footprint 'wide': use thesis or metric");
}

TEST(PerspectiveLabeler, RowsAboveTheLimitAreCleared) {
  // Rows 250 and 240, gap filled between, then rows < 544 - 300 = 244 cleared.
  const std::vector<LabelPoint> pts = {{500.0, 250.0, 0.0}, {500.0, 240.0, 0.0}};
  const LabelResult r = LabelRows(pts, Options());
  EXPECT_EQ(Class(r, 244, 500), 0);
  EXPECT_EQ(Class(r, 243, 500), 4);
  EXPECT_TRUE(std::isnan(r.metric.at<float>(240, 500)));
  EXPECT_FALSE(r.rows[240].labeled);
  EXPECT_EQ(r.used_points, (std::vector<int>{0}));
  LabelerOptions all = Options();
  all.max_label_rows = 0;
  EXPECT_EQ(LabelRows(pts, all).classes.at<uint8_t>(240, 500), 0);
}

TEST(PerspectiveLabeler, FineAndContinuousLabels) {
  LabelerOptions o = Options();
  o.classes = imu::ImuClasses::kFine;
  const std::vector<LabelPoint> pts = {{500.0, 540.0, 20.4}};
  const LabelResult fine = LabelRows(pts, o);
  EXPECT_EQ(fine.classes.at<uint8_t>(540, 500), 20);
  EXPECT_EQ(fine.classes.at<uint8_t>(0, 0), 36);
  o.classes = imu::ImuClasses::kContinuous;
  const LabelResult cont = LabelRows(pts, o);
  EXPECT_TRUE(cont.classes.empty());
  EXPECT_FLOAT_EQ(cont.metric.at<float>(540, 500), 20.4f);
}

TEST(PerspectiveLabeler, EmptyInputAndVelocityMask) {
  const LabelResult r = LabelRows({}, Options());
  EXPECT_EQ(r.labeled_pixels, 0);
  EXPECT_EQ(Class(r, 543, 0), 4);
  const LabelResult one = LabelRows({{500.0, 540.0, 1.0}}, Options());
  const cv::Mat mask = VelocityMask(one.metric, 5.306);
  EXPECT_FLOAT_EQ(mask.at<float>(540, 500), 5.306f);
  EXPECT_FLOAT_EQ(mask.at<float>(539, 500), 0.0f);
  EXPECT_EQ(cv::countNonZero(mask), 725);
}

TEST(PerspectiveLabeler, RecordsWhenEachPixelsPointWasDriven) {
  // Points at rows 500 and 496 (times 1.0 and 3.0 s), a gap of three rows between them, and a
  // point at row 200 (above the 300 label rows, cleared).
  std::vector<LabelPoint> pts = {{500.0, 500.0, 5.0}, {500.0, 496.0, 5.0}, {500.0, 200.0, 5.0}};
  pts[0].time_s = 1.0;
  pts[1].time_s = 3.0;
  pts[2].time_s = 9.0;
  EXPECT_TRUE(LabelRows(pts, Options()).time_s.empty());  // off by default
  LabelerOptions o = Options();
  o.record_time = true;
  const LabelResult r = LabelRows(pts, o);
  ASSERT_EQ(r.time_s.type(), CV_64FC1);
  EXPECT_DOUBLE_EQ(r.time_s.at<double>(500, 500), 1.0);
  EXPECT_DOUBLE_EQ(r.time_s.at<double>(500, 138), 1.0);  // the row's left end (h = 362)
  EXPECT_DOUBLE_EQ(r.time_s.at<double>(496, 500), 3.0);
  // Gap rows 499, 498, 497: linear in the row index, 1 + 2 * k / 4.
  EXPECT_DOUBLE_EQ(r.time_s.at<double>(499, 500), 1.5);
  EXPECT_DOUBLE_EQ(r.time_s.at<double>(498, 500), 2.0);
  EXPECT_DOUBLE_EQ(r.time_s.at<double>(497, 500), 2.5);
  EXPECT_DOUBLE_EQ(r.rows[498].time_s, 2.0);
  EXPECT_TRUE(std::isnan(r.time_s.at<double>(500, 137)));  // unlabeled
  EXPECT_TRUE(std::isnan(r.time_s.at<double>(200, 500)));  // cleared above the label rows
  // The gap up to row 200 is filled before the clearing: row 350 keeps its interpolated time.
  EXPECT_NEAR(r.time_s.at<double>(350, 500), 9.0 - 6.0 * 150.0 / 296.0, 1e-12);
  EXPECT_TRUE(std::isnan(r.time_s.at<double>(243, 500)));  // the first cleared row
  // As float, after an offset (the frame's stamp against its path sample).
  const cv::Mat t = LabelTimeImage(r, -0.25);
  ASSERT_EQ(t.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(t.at<float>(498, 500), 1.75f);
  EXPECT_TRUE(std::isnan(t.at<float>(0, 0)));
  // Recording the time changes nothing else.
  const LabelResult plain = LabelRows(pts, Options());
  EXPECT_EQ(cv::norm(plain.classes, r.classes, cv::NORM_INF), 0.0);
  EXPECT_EQ(plain.labeled_pixels, r.labeled_pixels);
}

}  // namespace
}  // namespace roughlabel::labeling
