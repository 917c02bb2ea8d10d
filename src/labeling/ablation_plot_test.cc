#include "roughlabel/labeling/ablation_plot.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

namespace roughlabel::labeling {
namespace {

using evaluation::AblationMetric;
using evaluation::Better;

// Pixels of exactly this RGB colour.
int Count(const cv::Mat& img, cv::Vec3b rgb) {
  int n = 0;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) n += img.at<cv::Vec3b>(r, c) == rgb ? 1 : 0;
  }
  return n;
}

evaluation::AblationTable Table() {
  return evaluation::SummarizeAblation({{"s1", "a", "acc", 0.5},
                                        {"s2", "a", "acc", 0.7},
                                        {"s1", "b", "acc", 0.9},
                                        {"s1", "a", "err", 1.0},
                                        {"s1", "b", "err", 3.0}},
                                       {"a", "b"},
                                       {{"acc", Better::kHigher, ""}, {"err", Better::kLower, ""}});
}

TEST(RenderAblationBars, BestBarIsOrangeAndLongest) {
  const cv::Mat img = RenderAblationBars(Table(), "acc", "acc");
  ASSERT_EQ(img.type(), CV_8UC3);
  const int orange = Count(img, {240, 140, 20}), blue = Count(img, {30, 90, 200});
  // b (0.9) is best: its filled bar is longer than a's (0.6), both 17 px tall.
  EXPECT_GT(orange, 0);
  EXPECT_GT(blue, 0);
  EXPECT_GT(orange, blue);
  EXPECT_EQ(img.rows, 40 + 40 + 2 * 26);
}

TEST(RenderAblationBars, NoValues) {
  const cv::Mat img = RenderAblationBars(Table(), "missing", "t");
  EXPECT_EQ(Count(img, {240, 140, 20}), 0);
  EXPECT_EQ(Count(img, {30, 90, 200}), 0);
}

TEST(RenderAblationSweep, LineVariantsBlueOthersRed) {
  const cv::Mat line = RenderAblationSweep(Table(), "err", "acc", {"a", "b"}, "t");
  EXPECT_GT(Count(line, {30, 90, 200}), 0);
  EXPECT_EQ(Count(line, {220, 30, 30}), 0);
  const cv::Mat marked = RenderAblationSweep(Table(), "err", "acc", {"a"}, "t");
  EXPECT_GT(Count(marked, {220, 30, 30}), 0);  // b is a marked point
}

// Pixels that are not white in columns [c0, c1) of rows [r0, r1).
int Inked(const cv::Mat& img, int r0, int r1, int c0, int c1) {
  int n = 0;
  for (int r = r0; r < r1; ++r) {
    for (int c = c0; c < c1; ++c) n += img.at<cv::Vec3b>(r, c) != cv::Vec3b(255, 255, 255) ? 1 : 0;
  }
  return n;
}

TEST(RenderAblationSweep, AMarkedPointAtTheRightEdgeKeepsItsNameInTheImage) {
  // b is the marked point with the largest x (err 3): its name goes left of the diamond.
  const auto table = evaluation::SummarizeAblation(
      {{"s1", "a", "acc", 0.5},
       {"s1", "nominal_rig_far_right", "acc", 0.9},
       {"s1", "a", "err", 1.0},
       {"s1", "nominal_rig_far_right", "err", 3.0}},
      {"a", "nominal_rig_far_right"}, {{"acc", Better::kHigher, ""}, {"err", Better::kLower, ""}});
  const cv::Mat img = RenderAblationSweep(table, "err", "acc", {"a"}, "t");
  // The plot frame ends 20 px before the edge; nothing is drawn in the last 15 columns.
  EXPECT_EQ(Inked(img, 0, img.rows, img.cols - 15, img.cols), 0);
  EXPECT_GT(Count(img, {220, 30, 30}), 0);
}

TEST(RenderAblationBars, ALongTitleFitsTheImage) {
  const std::string title(300, 'W');
  const cv::Mat img = RenderAblationBars(Table(), "acc", title, 600);
  EXPECT_EQ(Inked(img, 0, 30, img.cols - 8, img.cols), 0);
  EXPECT_GT(Inked(img, 0, 30, 10, 200), 0);  // the title is there, cut
}

}  // namespace
}  // namespace roughlabel::labeling
