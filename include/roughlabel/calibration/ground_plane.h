// The ground plane seen in a depth image (optional ground-plane factor, SPEC §8): RANSAC plane
// through the back-projected valid depth pixels of the image's bottom rows, refined by least
// squares on the inliers. n·x_cam + d = 0 with |n| = 1 and d > 0.
#pragma once

#include <opencv2/core.hpp>
#include <optional>

#include "roughlabel/calibration/problem.h"
#include "roughlabel/core/status.h"

namespace roughlabel::calibration {

struct GroundPlaneOptions {
  double bottom_fraction = 0.3;  // rows used: the bottom 30 % of the image
  int stride_px = 8;
  int iterations = 100;
  double inlier_threshold_m = 0.05;
  double min_inlier_fraction = 0.6;
  int min_points = 50;
  uint64_t seed = 1;

  Status Check() const;
};

std::optional<GroundPlaneMeasurement> FitGroundPlane(const cv::Mat& depth,
                                                     const PinholeCamera& camera,
                                                     const GroundPlaneOptions& options);

}  // namespace roughlabel::calibration
