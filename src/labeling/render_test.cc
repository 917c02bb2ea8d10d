#include "roughlabel/labeling/render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace roughlabel::labeling {
namespace {

TEST(Render, OverlayBlendsLabeledPixelsOnly) {
  cv::Mat rgb(4, 5, CV_8UC3, cv::Scalar(100, 100, 100));
  cv::Mat metric(4, 5, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  metric.at<float>(2, 3) = 30.0f;  // class 3: red (230, 20, 20)
  const cv::Mat out = RenderOverlay(rgb, metric, imu::ImuClasses::kCoarse, {}, 0.5);
  EXPECT_EQ(out.type(), CV_8UC3);
  EXPECT_EQ(out.at<cv::Vec3b>(2, 3), cv::Vec3b(165, 60, 60));
  EXPECT_EQ(out.at<cv::Vec3b>(0, 0), cv::Vec3b(100, 100, 100));
  EXPECT_EQ(rgb.at<cv::Vec3b>(2, 3), cv::Vec3b(100, 100, 100));  // input untouched
  const cv::Mat blank = RenderOverlay(cv::Mat(), metric, imu::ImuClasses::kCoarse, {{1, 1}});
  EXPECT_EQ(blank.size(), metric.size());
  EXPECT_EQ(blank.at<cv::Vec3b>(1, 1), cv::Vec3b(255, 255, 255));
}

TEST(Render, ColoursDifferPerClass) {
  EXPECT_NE(LabelColour(0, imu::ImuClasses::kCoarse), LabelColour(3, imu::ImuClasses::kCoarse));
  EXPECT_EQ(LabelColour(0, imu::ImuClasses::kFine)[2], 127);   // dark blue at 0
  EXPECT_EQ(LabelColour(35, imu::ImuClasses::kFine)[0], 127);  // dark red at 35
}

TEST(Render, PlotsHaveTheRequestedSizeAndInk) {
  PlotPanel p;
  p.title = "a";
  for (int i = 0; i < 100; ++i) {
    p.t.push_back(i * 0.01);
    p.y.push_back(std::sin(i * 0.1));
  }
  const cv::Mat plot = RenderTimeSeriesPlot({p, p}, 600, 200);
  EXPECT_EQ(plot.rows, 400);
  EXPECT_EQ(plot.cols, 600);
  cv::Mat grey;
  cv::extractChannel(plot, grey, 0);
  EXPECT_GT(cv::countNonZero(grey < 128), 100);
  Path path = {{0, 0, 0, 0}, {1, 10, 5, 0}};
  const cv::Mat pp = RenderPathPlot(path, "path", 400);
  EXPECT_EQ(pp.rows, 400);
}

}  // namespace
}  // namespace roughlabel::labeling
