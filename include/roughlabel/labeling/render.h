// Pictures for people: label overlays and signal / path plots, as RGB CV_8UC3 images
// (SPEC §10, thesis figs. 3.1-3.8, 4.3-4.10). Pure: the pipeline writes them.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "roughlabel/core/sensor_data.h"
#include "roughlabel/imu/roughness_metric.h"

namespace roughlabel::labeling {

// RGB colour of a label value: coarse 0 blue, 1 green, 2 orange, 3 red; fine and continuous
// on a blue-to-red ramp over 0..35.
cv::Vec3b LabelColour(double value, imu::ImuClasses classes);

// The frame (RGB CV_8UC3, or mono CV_8UC1; empty -> black width x height) with labeled
// pixels (metric not NaN) blended with their class colour (alpha), and the projected path
// points drawn as small white dots.
cv::Mat RenderOverlay(const cv::Mat& image, const cv::Mat& metric, imu::ImuClasses classes,
                      const std::vector<cv::Point2d>& path_pixels, double alpha = 0.45);

// The frame with every pixel of `classes` (CV_8UC1, the image's size) other than
// `no_information` blended with its coarse class colour (0 blue, 1 green, 2 orange, 3 red, as
// RenderOverlay), and the path points drawn as RenderOverlay does: the point-to-plane labels
// (Table 3.2 classes) for people, beside the IMU overlay.
cv::Mat RenderClassOverlay(const cv::Mat& image, const cv::Mat& classes, int no_information,
                           const std::vector<cv::Point2d>& path_pixels, double alpha = 0.45);

// One panel of a time-series plot.
struct PlotPanel {
  std::string title;
  std::vector<double> t;  // x axis (seconds)
  std::vector<double> y;
  cv::Vec3b colour = cv::Vec3b(30, 90, 200);
  bool steps = false;  // draw as a step function (classes)
};

// Stacked panels sharing the time axis, each with its own y range, axis labels and ticks.
cv::Mat RenderTimeSeriesPlot(const std::vector<PlotPanel>& panels, int width = 1400,
                             int panel_height = 240);

// The path in the plane, equal axes, start (green) and end (red) marked, grid in metres.
cv::Mat RenderPathPlot(const Path& path, const std::string& title, int size_px = 800);

}  // namespace roughlabel::labeling
