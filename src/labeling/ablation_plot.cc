#include "roughlabel/labeling/ablation_plot.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <set>

#include "plot_axes.h"

namespace roughlabel::labeling {
namespace {

using evaluation::AblationCell;
using evaluation::AblationTable;
using internal::kDarkGrey;
using internal::kGrey;
using internal::Text;
using internal::ToPixel;

// RGB, as every plot of the library.
const cv::Scalar kBlue(30, 90, 200);
const cv::Scalar kOrange(240, 140, 20);
const cv::Scalar kRed(220, 30, 30);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

int TextWidth(const std::string& s, double scale) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, 1, &baseline).width;
}

// A title on one line: shrunk down to scale 0.38 to fit `max_width_px`, then cut with "...".
void Title(cv::Mat& img, const std::string& title, int max_width_px) {
  double scale = 0.55;
  while (scale > 0.38 && TextWidth(title, scale) > max_width_px) scale -= 0.01;
  std::string shown = title;
  while (shown.size() > 3 && TextWidth(shown, scale) > max_width_px) {
    shown = shown.substr(0, shown.size() - 4) + "...";
  }
  Text(img, shown, {10, 22}, scale);
}

struct Range {
  double lo = 0.0, hi = 1.0;
  void Take(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

// lo..hi padded by 5 % (a single value gets a span of its own size, or 1).
Range Padded(double lo, double hi) {
  double span = hi - lo;
  if (!(span > 0.0)) span = std::max(1e-9, std::fabs(hi) > 0 ? std::fabs(hi) : 1.0);
  return {lo - 0.05 * span, hi + 0.05 * span};
}

void XGrid(cv::Mat& img, const Range& r, int x0, int x1, int y0, int y1, bool labels_below) {
  const double step = internal::NiceStep(r.hi - r.lo, 6);
  for (double v : internal::Ticks(r.lo, r.hi, step, internal::kMaxTicks)) {
    const int x = ToPixel(x0 + (v - r.lo) / (r.hi - r.lo) * (x1 - x0));
    cv::line(img, {x, y0}, {x, y1}, kGrey, 1);
    if (labels_below) {
      const std::string s = internal::FormatTick(v, step);
      Text(img, s, {x - TextWidth(s, 0.4) / 2, y1 + 16}, 0.4);
    }
  }
}

}  // namespace

cv::Mat RenderAblationBars(const AblationTable& table, const std::string& metric,
                           const std::string& title, int width_px) {
  std::vector<std::pair<std::string, AblationCell>> rows;
  for (const std::string& v : table.variants) {
    const AblationCell c = table.Cell(v, metric);
    if (c.n > 0) rows.push_back({v, c});
  }
  constexpr int kRowPx = 26, kTopPx = 40, kBottomPx = 40;
  const int height = kTopPx + kBottomPx + kRowPx * std::max<int>(1, rows.size());
  cv::Mat img(height, std::max(400, width_px), CV_8UC3, cv::Scalar(255, 255, 255));
  Title(img, title, img.cols - 20);
  if (rows.empty()) {
    Text(img, "no values", {10, kTopPx + 18}, 0.5, kDarkGrey);
    return img;
  }
  int names_px = 0;
  for (const auto& [name, cell] : rows) names_px = std::max(names_px, TextWidth(name, 0.45));
  const int x0 = 16 + names_px + 10, x1 = img.cols - 90;
  const int y0 = kTopPx, y1 = kTopPx + kRowPx * static_cast<int>(rows.size());
  Range r{0.0, 0.0};  // bars start at 0
  for (const auto& [name, cell] : rows) {
    r.Take(cell.mean - cell.sd);
    r.Take(cell.mean + cell.sd);
  }
  r = Padded(r.lo, r.hi);
  if (r.lo > 0) r.lo = 0;
  auto X = [&](double v) { return ToPixel(x0 + (v - r.lo) / (r.hi - r.lo) * (x1 - x0)); };
  XGrid(img, r, x0, x1, y0, y1, true);
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& [name, cell] = rows[i];
    const int yc = y0 + static_cast<int>(i) * kRowPx + kRowPx / 2;
    Text(img, name, {x0 - 10 - TextWidth(name, 0.45), yc + 5}, 0.45);
    const int a = X(0.0), b = X(cell.mean);
    cv::rectangle(img, {std::min(a, b), yc - 8}, {std::max(a, b), yc + 8},
                  cell.best ? kOrange : kBlue, cv::FILLED);
    if (cell.n > 1) {
      const int lo = X(cell.mean - cell.sd), hi = X(cell.mean + cell.sd);
      cv::line(img, {lo, yc}, {hi, yc}, internal::kBlack, 1, cv::LINE_AA);
      cv::line(img, {lo, yc - 5}, {lo, yc + 5}, internal::kBlack, 1, cv::LINE_AA);
      cv::line(img, {hi, yc - 5}, {hi, yc + 5}, internal::kBlack, 1, cv::LINE_AA);
    }
    Text(img, internal::Format(cell.mean), {x1 + 8, yc + 5}, 0.42, cell.best ? kOrange : kDarkGrey);
  }
  cv::rectangle(img, {x0, y0}, {x1, y1}, kDarkGrey, 1);
  Text(img, "mean over sessions, bar = +-1 sd; orange = best", {x0, y1 + 34}, 0.4, kDarkGrey);
  return img;
}

cv::Mat RenderAblationSweep(const AblationTable& table, const std::string& x_metric,
                            const std::string& y_metric,
                            const std::vector<std::string>& line_variants, const std::string& title,
                            int width_px, int height_px) {
  cv::Mat img(std::max(300, height_px), std::max(400, width_px), CV_8UC3,
              cv::Scalar(255, 255, 255));
  Title(img, title, img.cols - 20);
  struct Point {
    std::string name;
    double x, y, sd;
    bool on_line;
  };
  std::vector<Point> points;
  const std::set<std::string> on_line(line_variants.begin(), line_variants.end());
  for (const std::string& v : table.variants) {
    const AblationCell cx = table.Cell(v, x_metric), cy = table.Cell(v, y_metric);
    if (cx.n == 0 || cy.n == 0) continue;
    points.push_back({v, cx.mean, cy.mean, cy.n > 1 ? cy.sd : 0.0, on_line.count(v) > 0});
  }
  if (points.empty()) {
    Text(img, "no values", {10, 60}, 0.5, kDarkGrey);
    return img;
  }
  Range rx{points[0].x, points[0].x}, ry{points[0].y, points[0].y};
  for (const Point& p : points) {
    rx.Take(p.x);
    ry.Take(p.y - p.sd);
    ry.Take(p.y + p.sd);
  }
  rx = Padded(rx.lo, rx.hi);
  ry = Padded(ry.lo, ry.hi);
  const int x0 = 80, x1 = img.cols - 20, y0 = 40, y1 = img.rows - 50;
  auto X = [&](double v) { return ToPixel(x0 + (v - rx.lo) / (rx.hi - rx.lo) * (x1 - x0)); };
  auto Y = [&](double v) { return ToPixel(y1 - (v - ry.lo) / (ry.hi - ry.lo) * (y1 - y0)); };
  XGrid(img, rx, x0, x1, y0, y1, true);
  const double ystep = internal::NiceStep(ry.hi - ry.lo, 5);
  for (double v : internal::Ticks(ry.lo, ry.hi, ystep, internal::kMaxTicks)) {
    cv::line(img, {x0, Y(v)}, {x1, Y(v)}, kGrey, 1);
    const std::string s = internal::FormatTick(v, ystep);
    Text(img, s, {x0 - 6 - TextWidth(s, 0.4), Y(v) + 4}, 0.4);
  }
  cv::rectangle(img, {x0, y0}, {x1, y1}, kDarkGrey, 1);
  Text(img, x_metric, {x0 + (x1 - x0) / 2 - TextWidth(x_metric, 0.45) / 2, y1 + 38}, 0.45);
  std::vector<Point> line;
  for (const Point& p : points) {
    if (p.on_line) line.push_back(p);
  }
  std::stable_sort(line.begin(), line.end(),
                   [](const Point& a, const Point& b) { return a.x < b.x; });
  for (size_t i = 1; i < line.size(); ++i) {
    cv::line(img, {X(line[i - 1].x), Y(line[i - 1].y)}, {X(line[i].x), Y(line[i].y)}, kBlue, 2,
             cv::LINE_AA);
  }
  for (const Point& p : points) {
    const cv::Scalar colour = p.on_line ? kBlue : kRed;
    if (p.sd > 0) {
      cv::line(img, {X(p.x), Y(p.y - p.sd)}, {X(p.x), Y(p.y + p.sd)}, colour, 1, cv::LINE_AA);
    }
    if (p.on_line) {
      cv::circle(img, {X(p.x), Y(p.y)}, 4, colour, cv::FILLED, cv::LINE_AA);
    } else {
      const cv::Point c(X(p.x), Y(p.y));
      const std::vector<cv::Point> diamond = {
          {c.x, c.y - 7}, {c.x + 7, c.y}, {c.x, c.y + 7}, {c.x - 7, c.y}};
      cv::fillConvexPoly(img, diamond, colour, cv::LINE_AA);
      // Right of the marker, or left of it where the name would leave the image.
      const int w = TextWidth(p.name, 0.42);
      const int at = c.x + 10 + w <= img.cols - 4 ? c.x + 10 : c.x - 10 - w;
      Text(img, p.name, {at, c.y - 8}, 0.42, kRed);
    }
  }
  return img;
}

}  // namespace roughlabel::labeling
