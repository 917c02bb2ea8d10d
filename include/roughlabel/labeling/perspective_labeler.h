// Row-wise perspective labeler (SPEC §6; thesis §4.3). Pure: points in, images out.
#pragma once

#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "roughlabel/imu/roughness_metric.h"

namespace roughlabel::labeling {

// A kept path point with the IMU metric the robot felt there.
struct LabelPoint {
  double u = 0.0;       // column
  double v = 0.0;       // row
  double metric = 0.0;  // IMU roughness metric m (SPEC §3), before categorisation
  // Camera-frame z of the path point (m); NaN = unknown. Only the occlusion check uses it.
  double z_cam_m = std::numeric_limits<double>::quiet_NaN();
  // Footprint::kMetric: the half-width (px) to paint this point's row with (the projected
  // wheel tracks, ProjectedPathPoint::half_width_px); NaN = the point paints nothing.
  double half_width_px = std::numeric_limits<double>::quiet_NaN();
  // When the path point was driven (s, any origin the caller chooses; NaN = unknown). Only
  // LabelerOptions::record_time uses it.
  double time_s = std::numeric_limits<double>::quiet_NaN();
};

// How wide each path point's row is painted (issue 20, part 3).
enum class Footprint {
  kThesis,  // h_i = start_width_px / 2 - i * shrink_px_per_point (SPEC §6, thesis §4.3)
  kMetric   // h_i = the point's LabelPoint::half_width_px: the ground between the wheel tracks
};
StatusOr<Footprint> ParseFootprint(const std::string& name);  // thesis, metric
std::string FootprintName(Footprint footprint);

struct LabelerOptions {
  int width = 1024;
  int height = 544;
  // First row's width: h_0 = start_width_px / 2 pixels each side of the centre (725 -> 362,
  // a 725 px row). Point i of the walk has h_i = h_0 - i * shrink_px_per_point.
  int start_width_px = 725;
  int shrink_px_per_point = 1;
  // kMetric ignores start_width_px and shrink_px_per_point and walks every point.
  Footprint footprint = Footprint::kThesis;
  // Only the bottom max_label_rows rows (rows >= height - max_label_rows) keep labels;
  // <= 0 keeps every row.
  int max_label_rows = 300;
  bool fill_gaps = true;  // interpolate centre, half-width and metric across unlabeled rows
  imu::ImuClasses classes = imu::ImuClasses::kCoarse;
  // Also fill LabelResult::time_s: per labeled pixel, LabelPoint::time_s of the point (or gap
  // row) that painted it. Off by default: the image costs a fill and a pass per frame.
  bool record_time = false;

  // width, height, start_width_px >= 1; shrink_px_per_point >= 0.
  Status Check() const;
};

// What happened to one image row.
struct RowLabel {
  bool labeled = false;
  bool interpolated = false;  // filled by gap interpolation
  double centre_px = 0.0;     // round(u) of the (last) point that labeled the row
  double half_width_px = 0.0;
  double metric = 0.0;
  // Camera-frame z (m) of the path point that painted the row last; on a gap row 1 / z is
  // interpolated linearly in the row index (exact for a ground plane). NaN = unknown.
  double range_m = std::numeric_limits<double>::quiet_NaN();
  // LabelPoint::time_s of that point; on a gap row linear in the row index. NaN = unknown.
  double time_s = std::numeric_limits<double>::quiet_NaN();
};

struct LabelResult {
  cv::Mat metric;  // CV_32FC1, the metric on labeled pixels, NaN elsewhere
  // CV_32FC1: per labeled pixel, the camera z (m) of the path point (or gap row) that painted
  // it (LabelPoint::z_cam_m; NaN where unknown or unlabeled). Where the path turns, several
  // points share a row at different z, so the per-pixel value, not the row's, is the one the
  // occlusion check compares with the depth.
  cv::Mat range_m;
  // CV_64FC1 with LabelerOptions::record_time (else empty): per labeled pixel, the
  // LabelPoint::time_s of the point (or gap row) that painted it, NaN elsewhere. Lets an
  // evaluation ask whether the label lies where the robot was when it felt the metric.
  cv::Mat time_s;
  // CV_8UC1 classes (coarse / fine), the no-information value elsewhere; empty when the
  // classes are continuous (the metric image is then the label).
  cv::Mat classes;
  std::vector<RowLabel> rows;  // one per image row, after clearing
  // Indices into the input points of the points that labeled at least one row that was kept.
  std::vector<int> used_points;
  int labeled_pixels = 0;
};

// Labels an image from the kept path points, given in path order (SPEC §6):
//  1. the walk starts at the point nearest the bottom of the image (largest v; the first of
//     equals) and goes on in path order; points before it are not used;
//  2. point i of the walk labels row round(v_i), columns round(u_i) - h_i .. round(u_i) + h_i
//     clipped to the image, with its metric; a later point overwrites an earlier one where
//     they overlap; kThesis: h_i = h_0 - i * shrink and the walk stops when h_i < 0; kMetric:
//     h_i = round(min(half_width_px, width)), a point without one is skipped;
//  3. each run of unlabeled rows between two labeled rows gets, per row, centre, half-width
//     and metric linearly interpolated in the row index (span round(c) +- round(h));
//  4. rows above the bottom max_label_rows rows are cleared.
// Classes (Table 3.1, or the 36 fine classes) come from the double-precision metric of the
// point or interpolated row that painted each pixel.
LabelResult LabelRows(const std::vector<LabelPoint>& points, const LabelerOptions& options);

// LabelResult::time_s + offset_s as CV_32FC1 (NaN where unlabeled), e.g. the seconds after a
// frame's stamp: float keeps ~2 us at 30 s. `labels.time_s` must not be empty.
cv::Mat LabelTimeImage(const LabelResult& labels, double offset_s);

// §5.4.2.3: the mean speed on labeled pixels (metric not NaN), 0 elsewhere. CV_32FC1.
cv::Mat VelocityMask(const cv::Mat& metric, double mean_speed_mps);

}  // namespace roughlabel::labeling
