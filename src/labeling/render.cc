#include "roughlabel/labeling/render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "plot_axes.h"

namespace roughlabel::labeling {

using internal::Format;
using internal::kBlack;
using internal::kDarkGrey;
using internal::kGrey;
using internal::kMaxTicks;
using internal::NiceStep;
using internal::Text;
using internal::Ticks;
using internal::ToPixel;

cv::Vec3b LabelColour(double value, imu::ImuClasses classes) {
  if (classes == imu::ImuClasses::kCoarse) {
    static const cv::Vec3b kCoarse[4] = {
        {30, 60, 255}, {20, 190, 40}, {255, 160, 0}, {230, 20, 20}};
    const int k = std::clamp(static_cast<int>(std::lround(value)), 0, 3);
    return kCoarse[k];
  }
  // Blue -> cyan -> green -> yellow -> red over 0..35.
  const double x = std::clamp(value / 35.0, 0.0, 1.0);
  const double r = std::clamp(1.5 - std::fabs(4.0 * x - 3.0), 0.0, 1.0);
  const double g = std::clamp(1.5 - std::fabs(4.0 * x - 2.0), 0.0, 1.0);
  const double b = std::clamp(1.5 - std::fabs(4.0 * x - 1.0), 0.0, 1.0);
  return cv::Vec3b(static_cast<uint8_t>(255 * r), static_cast<uint8_t>(255 * g),
                   static_cast<uint8_t>(255 * b));
}

namespace {

// The frame as RGB to draw on (a black one of `size` when there is none).
cv::Mat OverlayBase(const cv::Mat& image, const cv::Size& size) {
  cv::Mat out;
  if (image.empty()) {
    out = cv::Mat(size, CV_8UC3, cv::Scalar(0, 0, 0));
  } else if (image.channels() == 1) {
    cv::cvtColor(image, out, cv::COLOR_GRAY2RGB);
  } else {
    out = image.clone();
  }
  CHECK_EQ(out.size(), size);
  return out;
}

void Blend(const cv::Vec3b& colour, double alpha, cv::Vec3b* pixel) {
  for (int k = 0; k < 3; ++k) {
    (*pixel)[k] =
        static_cast<uint8_t>(std::lround((1.0 - alpha) * (*pixel)[k] + alpha * colour[k]));
  }
}

void DrawPath(const std::vector<cv::Point2d>& path_pixels, cv::Mat* out) {
  for (const auto& px : path_pixels) {
    cv::circle(*out,
               cv::Point(static_cast<int>(std::lround(px.x)), static_cast<int>(std::lround(px.y))),
               1, cv::Scalar(255, 255, 255), cv::FILLED);
  }
}

}  // namespace

cv::Mat RenderOverlay(const cv::Mat& image, const cv::Mat& metric, imu::ImuClasses classes,
                      const std::vector<cv::Point2d>& path_pixels, double alpha) {
  cv::Mat out = OverlayBase(image, metric.size());
  for (int r = 0; r < out.rows; ++r) {
    const float* m = metric.ptr<float>(r);
    cv::Vec3b* p = out.ptr<cv::Vec3b>(r);
    for (int c = 0; c < out.cols; ++c) {
      if (std::isnan(m[c])) continue;
      const double value =
          classes == imu::ImuClasses::kContinuous ? m[c] : imu::LabelValue(m[c], classes);
      Blend(LabelColour(value, classes), alpha, &p[c]);
    }
  }
  DrawPath(path_pixels, &out);
  return out;
}

cv::Mat RenderClassOverlay(const cv::Mat& image, const cv::Mat& classes, int no_information,
                           const std::vector<cv::Point2d>& path_pixels, double alpha) {
  CHECK_EQ(classes.type(), CV_8UC1);
  cv::Mat out = OverlayBase(image, classes.size());
  for (int r = 0; r < out.rows; ++r) {
    const uint8_t* k = classes.ptr<uint8_t>(r);
    cv::Vec3b* p = out.ptr<cv::Vec3b>(r);
    for (int c = 0; c < out.cols; ++c) {
      if (k[c] == no_information) continue;
      Blend(LabelColour(k[c], imu::ImuClasses::kCoarse), alpha, &p[c]);
    }
  }
  DrawPath(path_pixels, &out);
  return out;
}

cv::Mat RenderTimeSeriesPlot(const std::vector<PlotPanel>& panels, int width, int panel_height) {
  const int left = 80, right = 20, top = 28, bottom = 34;
  cv::Mat img(panel_height * std::max<size_t>(1, panels.size()), width, CV_8UC3,
              cv::Scalar(255, 255, 255));
  double t0 = 0.0, t1 = 1.0;
  bool have_t = false;
  for (const auto& p : panels) {
    if (p.t.empty()) continue;
    const double a = p.t.front(), b = p.t.back();
    t0 = have_t ? std::min(t0, a) : a;
    t1 = have_t ? std::max(t1, b) : b;
    have_t = true;
  }
  if (!(t1 > t0)) t1 = t0 + 1.0;
  const int pw = width - left - right;
  for (size_t k = 0; k < panels.size(); ++k) {
    const PlotPanel& p = panels[k];
    const int y0 = static_cast<int>(k) * panel_height + top;
    const int ph = panel_height - top - bottom;
    double lo = 0.0, hi = 1.0;
    bool any = false;
    for (double v : p.y) {
      if (!std::isfinite(v)) continue;
      lo = any ? std::min(lo, v) : v;
      hi = any ? std::max(hi, v) : v;
      any = true;
    }
    if (!(hi > lo)) {
      lo -= 0.5;
      hi += 0.5;
    }
    const double pad = 0.05 * (hi - lo);
    lo -= pad;
    hi += pad;
    auto X = [&](double t) { return left + (t - t0) / (t1 - t0) * pw; };
    auto Y = [&](double v) { return y0 + ph - (v - lo) / (hi - lo) * ph; };
    // Grid and ticks.
    for (double v : Ticks(lo, hi, NiceStep(hi - lo, 5), kMaxTicks)) {
      const int y = ToPixel(Y(v));
      cv::line(img, {left, y}, {left + pw, y}, kGrey, 1);
      Text(img, Format(v), {6, y + 4}, 0.4);
    }
    // Ticks at round times since t0.
    for (double dt : Ticks(0.0, t1 - t0, NiceStep(t1 - t0, 10), kMaxTicks)) {
      const int x = ToPixel(X(t0 + dt));
      cv::line(img, {x, y0}, {x, y0 + ph}, kGrey, 1);
      Text(img, Format(dt), {x - 12, y0 + ph + 16}, 0.4);
    }
    cv::rectangle(img, {left, y0}, {left + pw, y0 + ph}, kDarkGrey, 1);
    Text(img, p.title, {left, y0 - 8}, 0.5);
    Text(img, "t - t0 [s]", {left + pw - 70, y0 + ph + 30}, 0.4, kDarkGrey);
    // Data.
    const cv::Scalar colour(p.colour[0], p.colour[1], p.colour[2]);
    std::vector<cv::Point> line;
    line.reserve(p.y.size() * (p.steps ? 2 : 1));
    const size_t n = std::min(p.t.size(), p.y.size());
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(p.y[i])) continue;
      const cv::Point pt(ToPixel(X(p.t[i])), ToPixel(Y(p.y[i])));
      if (p.steps && !line.empty()) line.emplace_back(pt.x, line.back().y);
      line.push_back(pt);
    }
    if (line.size() >= 2) {
      cv::polylines(img, std::vector<std::vector<cv::Point>>{line}, false, colour, 1, cv::LINE_AA);
    } else if (line.size() == 1) {
      cv::circle(img, line[0], 2, colour, cv::FILLED);
    }
  }
  return img;
}

cv::Mat RenderPathPlot(const Path& path, const std::string& title, int size_px) {
  cv::Mat img(size_px, size_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const int margin = 60;
  const int inner = size_px - 2 * margin;
  Text(img, title, {margin, 30}, 0.55);
  if (path.empty()) return img;
  double xmin = path[0].x_m, xmax = xmin, ymin = path[0].y_m, ymax = ymin;
  for (const auto& p : path) {
    xmin = std::min(xmin, p.x_m);
    xmax = std::max(xmax, p.x_m);
    ymin = std::min(ymin, p.y_m);
    ymax = std::max(ymax, p.y_m);
  }
  const double span = std::max({xmax - xmin, ymax - ymin, 1.0}) * 1.05;
  const double xc = 0.5 * (xmin + xmax), yc = 0.5 * (ymin + ymax);
  // Screen: x to the right, y (left of the robot) up.
  auto U = [&](double x) { return margin + ((x - xc) / span + 0.5) * inner; };
  auto V = [&](double y) { return margin + (0.5 - (y - yc) / span) * inner; };
  const double step = NiceStep(span, 8);
  for (double x : Ticks(xc - span / 2, xc + span / 2, step, kMaxTicks)) {
    const int u = ToPixel(U(x));
    cv::line(img, {u, margin}, {u, margin + inner}, kGrey, 1);
    Text(img, Format(x), {u - 14, margin + inner + 18}, 0.4);
  }
  for (double y : Ticks(yc - span / 2, yc + span / 2, step, kMaxTicks)) {
    const int v = ToPixel(V(y));
    cv::line(img, {margin, v}, {margin + inner, v}, kGrey, 1);
    Text(img, Format(y), {4, v + 4}, 0.4);
  }
  cv::rectangle(img, {margin, margin}, {margin + inner, margin + inner}, kDarkGrey, 1);
  Text(img, "x [m]", {margin + inner - 40, margin + inner + 40}, 0.45, kDarkGrey);
  Text(img, "y [m]", {8, margin - 10}, 0.45, kDarkGrey);
  std::vector<cv::Point> line;
  line.reserve(path.size());
  for (const auto& p : path) {
    line.emplace_back(ToPixel(U(p.x_m)), ToPixel(V(p.y_m)));
  }
  cv::polylines(img, std::vector<std::vector<cv::Point>>{line}, false, cv::Scalar(30, 90, 200), 2,
                cv::LINE_AA);
  cv::circle(img, line.front(), 6, cv::Scalar(20, 170, 40), cv::FILLED);
  cv::circle(img, line.back(), 6, cv::Scalar(220, 30, 30), cv::FILLED);
  return img;
}

}  // namespace roughlabel::labeling
