#include "roughlabel/labeling/render.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <thread>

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

TEST(Render, ClassOverlayBlendsEveryClassButNoInformation) {
  cv::Mat grey(3, 4, CV_8UC1, cv::Scalar(100));
  cv::Mat classes(3, 4, CV_8UC1, cv::Scalar(4));  // 4: no information
  classes.at<uint8_t>(0, 1) = 0;                  // blue (30, 60, 255)
  classes.at<uint8_t>(1, 2) = 2;                  // orange (255, 160, 0)
  classes.at<uint8_t>(2, 3) = 3;                  // red (230, 20, 20)
  const cv::Mat out = RenderClassOverlay(grey, classes, 4, {{0, 2}}, 0.5);
  ASSERT_EQ(out.type(), CV_8UC3);
  // 0.5 * 100 + 0.5 * colour, rounded half away from zero.
  EXPECT_EQ(out.at<cv::Vec3b>(0, 1), cv::Vec3b(65, 80, 178));
  EXPECT_EQ(out.at<cv::Vec3b>(1, 2), cv::Vec3b(178, 130, 50));
  EXPECT_EQ(out.at<cv::Vec3b>(2, 3), cv::Vec3b(165, 60, 60));
  EXPECT_EQ(out.at<cv::Vec3b>(0, 0), cv::Vec3b(100, 100, 100));  // no information
  EXPECT_EQ(out.at<cv::Vec3b>(2, 0), cv::Vec3b(255, 255, 255));  // a path point
  EXPECT_EQ(out.at<cv::Vec3b>(1, 3), cv::Vec3b(100, 100, 100));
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

// Runs fn on its own thread; a hang (not done after 20 s) ends the test binary with a message,
// since the thread cannot be stopped.
void ExpectFinishes(const char* what, std::function<void()> fn) {
  auto done = std::make_shared<std::atomic<bool>>(false);
  std::thread([fn, done] {
    fn();
    *done = true;
  }).detach();
  for (int i = 0; i < 2000 && !*done; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!*done) {
    std::fprintf(stderr, "FAILED: %s did not finish within 20 s (a grid loop that never ends)\n",
                 what);
    std::_Exit(1);
  }
}

TEST(Render, PlotsOfHugeNearlyConstantValuesFinish) {
  // IMU at 1e300, stamps at 1e300: lo + step == lo, a loop adding the step never ended.
  PlotPanel p;
  p.title = "huge";
  for (int i = 0; i < 50; ++i) {
    p.t.push_back(1e300 + i);
    p.y.push_back(i % 2 == 0 ? 1e300 : std::nextafter(1e300, 2e300));
  }
  PlotPanel q = p;
  q.y.assign(q.t.size(), 1e300);  // constant: span 0 after the +-0.5 (lost at 1e300)
  PlotPanel inf = p;
  inf.t = {0.0, 1.0};
  inf.y = {-1.7e308, 1.7e308};  // span overflows to inf
  ExpectFinishes("RenderTimeSeriesPlot", [p, q, inf] {
    const cv::Mat plot = RenderTimeSeriesPlot({p, q, inf}, 600, 200);
    EXPECT_EQ(plot.rows, 600);
  });
  Path path;
  for (int i = 0; i < 20; ++i) path.push_back({1.0 * i, 1e300, 1e300 + i, 0.0});
  ExpectFinishes("RenderPathPlot", [path] { EXPECT_EQ(RenderPathPlot(path, "p", 400).rows, 400); });
  Path wide = {{0, -1.7e308, 0, 0}, {1, 1.7e308, 0, 0}, {2, std::nan(""), 0, 0}};
  ExpectFinishes("RenderPathPlot", [wide] { EXPECT_EQ(RenderPathPlot(wide, "p", 400).rows, 400); });
}

}  // namespace
}  // namespace roughlabel::labeling
