#include "roughlabel/labeling/perspective_labeler.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "roughlabel/core/options_check.h"

namespace roughlabel::labeling {
namespace {

// Paints columns centre +- half of `row` with the metric, and (when `classes` is not empty)
// its class, computed from the double-precision metric.
void PaintRow(LabelResult& result, imu::ImuClasses mode, int row, long centre, long half,
              double value, double range_m, double time_s) {
  const long lo = std::max(0L, centre - half);
  const long hi = std::min(static_cast<long>(result.metric.cols) - 1, centre + half);
  float* p = result.metric.ptr<float>(row);
  for (long c = lo; c <= hi; ++c) p[c] = static_cast<float>(value);
  float* z = result.range_m.ptr<float>(row);
  for (long c = lo; c <= hi; ++c) z[c] = static_cast<float>(range_m);
  if (!result.time_s.empty()) {
    double* t = result.time_s.ptr<double>(row);
    for (long c = lo; c <= hi; ++c) t[c] = time_s;
  }
  if (!result.classes.empty()) {
    const uint8_t k = static_cast<uint8_t>(imu::LabelValue(value, mode));
    uint8_t* q = result.classes.ptr<uint8_t>(row);
    for (long c = lo; c <= hi; ++c) q[c] = k;
  }
}

}  // namespace

LabelResult LabelRows(const std::vector<LabelPoint>& points, const LabelerOptions& options) {
  CHECK_GT(options.width, 0);
  CHECK_GT(options.height, 0);
  const int W = options.width, H = options.height;
  LabelResult result;
  // Filled with std::fill, not cv::Scalar: OpenCV's scalar fill was ~10 % of a relabel.
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  result.metric.create(H, W, CV_32FC1);
  std::fill_n(result.metric.ptr<float>(0), result.metric.total(), kNaN);
  result.range_m.create(H, W, CV_32FC1);
  std::fill_n(result.range_m.ptr<float>(0), result.range_m.total(), kNaN);
  if (options.record_time) {
    result.time_s.create(H, W, CV_64FC1);
    std::fill_n(result.time_s.ptr<double>(0), result.time_s.total(),
                std::numeric_limits<double>::quiet_NaN());
  }
  result.rows.assign(H, RowLabel{});
  const bool categorical = options.classes != imu::ImuClasses::kContinuous;
  const int no_info = categorical ? static_cast<int>(imu::NoInformationValue(options.classes)) : 0;
  if (categorical) {
    result.classes.create(H, W, CV_8UC1);
    std::fill_n(result.classes.ptr<uint8_t>(0), result.classes.total(),
                static_cast<uint8_t>(no_info));
  }
  std::vector<int> row_point(H, -1);  // the point that last labeled each row

  // 1. Start at the point nearest the bottom of the image.
  int first = -1;
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    if (first < 0 || points[i].v > points[first].v) first = i;
  }
  // 2. Paint one row per point, narrowing by shrink_px_per_point per point (thesis) or as
  // wide as the point's projected track (metric).
  const long h0 = options.start_width_px / 2;
  const bool metric = options.footprint == Footprint::kMetric;
  // The walk's points: [first, end); half_width(i) < 0 skips point i.
  int end = first < 0 ? 0 : static_cast<int>(points.size());
  if (first >= 0 && !metric && options.shrink_px_per_point > 0) {
    end = std::min<long>(end, first + h0 / options.shrink_px_per_point + 1);
  }
  const auto half_width = [&](int i) -> long {
    if (!metric) return h0 - static_cast<long>(i - first) * options.shrink_px_per_point;
    const double h = points[i].half_width_px;
    return std::isfinite(h) ? std::lround(std::min(std::max(h, 0.0), double(W))) : -1;
  };
  if (first >= 0) {
    for (int i = first; i < end; ++i) {
      const long h = half_width(i);
      if (h < 0) continue;
      const LabelPoint& p = points[i];
      const long row = std::lround(p.v);
      if (row < 0 || row >= H) continue;
      const long centre = std::lround(p.u);
      PaintRow(result, options.classes, static_cast<int>(row), centre, h, p.metric, p.z_cam_m,
               p.time_s);
      RowLabel& r = result.rows[row];
      r.labeled = true;
      r.centre_px = static_cast<double>(centre);
      r.half_width_px = static_cast<double>(h);
      r.metric = p.metric;
      r.range_m = p.z_cam_m;
      r.time_s = p.time_s;
      row_point[row] = i;
    }
  }
  // 3. Gap filling between consecutive labeled rows.
  if (options.fill_gaps) {
    int previous = -1;
    for (int row = 0; row < H; ++row) {
      if (!result.rows[row].labeled || result.rows[row].interpolated) continue;
      if (previous >= 0 && row - previous > 1) {
        const RowLabel a = result.rows[previous], b = result.rows[row];
        for (int r = previous + 1; r < row; ++r) {
          const double alpha = static_cast<double>(r - previous) / (row - previous);
          RowLabel& g = result.rows[r];
          g.labeled = true;
          g.interpolated = true;
          g.centre_px = a.centre_px + alpha * (b.centre_px - a.centre_px);
          g.half_width_px = a.half_width_px + alpha * (b.half_width_px - a.half_width_px);
          g.metric = a.metric + alpha * (b.metric - a.metric);
          g.range_m = 1.0 / (1.0 / a.range_m + alpha * (1.0 / b.range_m - 1.0 / a.range_m));
          g.time_s = a.time_s + alpha * (b.time_s - a.time_s);
          PaintRow(result, options.classes, r, std::lround(g.centre_px),
                   std::lround(g.half_width_px), g.metric, g.range_m, g.time_s);
        }
      }
      previous = row;
    }
  }
  // 4. Keep only the bottom max_label_rows rows.
  const int first_kept_row =
      options.max_label_rows > 0 ? std::max(0, H - options.max_label_rows) : 0;
  for (int row = 0; row < first_kept_row; ++row) {
    result.rows[row] = RowLabel{};
    row_point[row] = -1;
    std::fill_n(result.metric.ptr<float>(row), W, kNaN);
    std::fill_n(result.range_m.ptr<float>(row), W, kNaN);
    if (!result.time_s.empty()) {
      std::fill_n(result.time_s.ptr<double>(row), W, std::numeric_limits<double>::quiet_NaN());
    }
    if (categorical)
      std::fill_n(result.classes.ptr<uint8_t>(row), W, static_cast<uint8_t>(no_info));
  }
  // Points that labeled a kept row (a point can be the last of only one row; points
  // overwritten in a shared row still count, they labeled pixels of it).
  std::vector<char> used(points.size(), 0);
  if (first >= 0) {
    for (int i = first; i < end; ++i) {
      if (half_width(i) < 0) continue;
      const long row = std::lround(points[i].v);
      if (row >= first_kept_row && row < H) used[i] = 1;
    }
  }
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    if (used[i]) result.used_points.push_back(i);
  }
  int labeled = 0;
  for (int row = first_kept_row; row < H; ++row) {
    const float* m = result.metric.ptr<float>(row);
    for (int col = 0; col < W; ++col) labeled += std::isnan(m[col]) ? 0 : 1;
  }
  result.labeled_pixels = labeled;
  return result;
}

StatusOr<Footprint> ParseFootprint(const std::string& name) {
  if (name == "thesis") return Footprint::kThesis;
  if (name == "metric") return Footprint::kMetric;
  return Status::Error("unknown --footprint '" + name + "': use thesis or metric");
}

std::string FootprintName(Footprint footprint) {
  return footprint == Footprint::kThesis ? "thesis" : "metric";
}

cv::Mat LabelTimeImage(const LabelResult& labels, double offset_s) {
  CHECK_EQ(labels.time_s.type(), CV_64FC1);
  cv::Mat out(labels.time_s.size(), CV_32FC1);
  for (int r = 0; r < out.rows; ++r) {
    const double* t = labels.time_s.ptr<double>(r);
    float* o = out.ptr<float>(r);
    for (int c = 0; c < out.cols; ++c) o[c] = static_cast<float>(t[c] + offset_s);  // NaN stays
  }
  return out;
}

cv::Mat VelocityMask(const cv::Mat& metric, double mean_speed_mps) {
  CHECK_EQ(metric.type(), CV_32FC1);
  cv::Mat mask(metric.size(), CV_32FC1);
  const float speed = static_cast<float>(mean_speed_mps);
  for (int r = 0; r < metric.rows; ++r) {
    const float* m = metric.ptr<float>(r);
    float* out = mask.ptr<float>(r);
    for (int c = 0; c < metric.cols; ++c) out[c] = std::isnan(m[c]) ? 0.0f : speed;
  }
  return mask;
}

Status LabelerOptions::Check() const {
  ROUGHLABEL_CHECK_FIELD(width >= 1, "width", ">= 1 px", width);
  ROUGHLABEL_CHECK_FIELD(height >= 1, "height", ">= 1 px", height);
  // 65536 px: wider than any image; beyond, the row arithmetic is driven by a typo.
  ROUGHLABEL_CHECK_FIELD(InRange(start_width_px, 1, 65536), "start_width_px", "in 1..65536 px",
                         start_width_px);
  ROUGHLABEL_CHECK_FIELD(InRange(shrink_px_per_point, 0, 65536), "shrink_px_per_point",
                         "in 0..65536 px", shrink_px_per_point);
  ROUGHLABEL_CHECK_FIELD(max_label_rows >= 0, "max_label_rows", ">= 0 (0 = all)", max_label_rows);
  return Status::Ok();
}

}  // namespace roughlabel::labeling
