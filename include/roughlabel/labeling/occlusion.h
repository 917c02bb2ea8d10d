// Occlusion check (issue 20): a path point hidden behind nearer terrain (a crest, a rock) is
// painted by the row labeler onto whatever is in front of it. Where depth exists, a labeled
// pixel whose depth is shorter than the camera-frame z of the path point that painted it
// by more than a tolerance sees something in front of that point: it gets no label. Pure.
#pragma once

#include <opencv2/core.hpp>

#include "roughlabel/core/status.h"
#include "roughlabel/labeling/perspective_labeler.h"

namespace roughlabel::labeling {

struct OcclusionOptions {
  // tolerance(z) = max(min_tolerance_m, tolerance_per_m2 * z^2, tolerance_fraction * z).
  // Stereo depth noise grows as sigma = z^2 sigma_d / (f B); the default 0.0036 / m is 3 sigma
  // of the simulated stereo (sigma_d 0.15 px, f 600 px, B 0.21 m: 3 * 0.15 / 126 = 0.00357),
  // 0.36 m at 10 m. The fraction absorbs the flat-ground model's own error: the path point is
  // placed path_height_m below the robot frame, so a ground height difference dh between here
  // and there (or a body pitch) moves where its ray meets the ground by about dh / h_camera of
  // the range: 0.5 m on a 5 % slope 10 m ahead is 25 % of z for a camera 2.1 m up.
  double min_tolerance_m = 0.5;
  double tolerance_per_m2 = 0.0036;
  double tolerance_fraction = 0.3;

  // All finite and >= 0; tolerance_fraction < 1.
  Status Check() const;
};

// max(min_tolerance_m, tolerance_per_m2 * range_m^2, tolerance_fraction * range_m).
double OcclusionTolerance(double range_m, const OcclusionOptions& options);

// True when the pixel's depth is valid (finite, > 0), the path point's z is finite and
// depth_m < range_m - OcclusionTolerance(range_m).
bool IsOccluded(double depth_m, double range_m, const OcclusionOptions& options);

// Clears the occluded pixels of `labels` (metric NaN, class `no_information`) using each
// pixel's LabelResult::range_m and `depth` (CV_32FC1 metres, NaN / 0 invalid, the label's size);
// updates labels->labeled_pixels and returns the number of pixels cleared. Pixels without
// valid depth keep their label.
int ClearOccludedPixels(const cv::Mat& depth, const OcclusionOptions& options, int no_information,
                        LabelResult* labels);

}  // namespace roughlabel::labeling
