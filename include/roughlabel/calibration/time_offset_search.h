// Coarse camera-IMU time-offset search (SPEC §8): the robot's yaw increments between
// consecutive images, measured from the images, are correlated with the gyro's integrated
// yaw over the same interval shifted by a candidate offset; the best candidate (refined by a
// parabola through its neighbours) starts the joint solve.
#pragma once

#include <vector>

#include "roughlabel/calibration/propagation.h"
#include "roughlabel/core/status.h"

namespace roughlabel::calibration {

// Yaw of the robot between two images stamped t0 < t1 (camera clock), from the images.
struct ImageYawIncrement {
  double t0_s = 0.0;
  double t1_s = 0.0;
  double dyaw_rad = 0.0;
};

struct TimeOffsetSearchOptions {
  double min_offset_s = -0.3;
  double max_offset_s = 0.3;
  double step_s = 0.001;
  int min_samples = 20;
  // Below this standard deviation of the image yaw rate there are no turns to correlate.
  double min_yaw_rate_std_radps = 0.02;
  // Image increments faster than this are PnP failures (e.g. a flipped solution): dropped.
  double max_yaw_rate_radps = 1.5;
  // After a first search, increments off the gyro by more than this many median absolute
  // deviations (at least min_outlier_rad) are dropped and the search repeated.
  double outlier_mads = 5.0;
  double min_outlier_rad = 0.005;

  Status Check() const;
};

struct TimeOffsetSearchResult {
  double time_offset_s = 0.0;
  double correlation = 0.0;  // Pearson correlation at the best offset
  double yaw_rate_std_radps = 0.0;
  int num_samples = 0;
  int num_outliers = 0;
};

StatusOr<TimeOffsetSearchResult> CoarseTimeOffsetSearch(
    const std::vector<ImageYawIncrement>& image_yaw, const DeadReckoningTable& dr,
    const TimeOffsetSearchOptions& options);

}  // namespace roughlabel::calibration
