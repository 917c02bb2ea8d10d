// Confusion counts per range bin (issue 20 part 0): the same pixel-wise comparison as
// AccumulateConfusion, split by the range (camera z, metres) of the ground point each pixel
// sees, in the footprint's bins [0, 5), [5, 10), [10, 20), >= 20 m (footprint.h). A pixel
// without a range (NaN: sky, above the truth rows) is in no bin. Pure: images in, counts out.
#pragma once

#include <array>
#include <opencv2/core.hpp>

#include "roughlabel/core/status.h"
#include "roughlabel/evaluation/confusion.h"
#include "roughlabel/evaluation/footprint.h"

namespace roughlabel::evaluation {

using RangeConfusion = std::array<ConfusionMatrix, kFootprintBins>;

// A RangeConfusion of `num_classes` classes, all counts 0.
RangeConfusion MakeRangeConfusion(int num_classes);

// Adds the pair (gt, pred) to `bins[b]` for the pixels whose `range_m` (CV_32FC1, same size)
// falls in bin b, with the rules of AccumulateConfusion (ignore value, skip_unpredicted).
// Errors: those of AccumulateConfusion, a range image of the wrong type or size.
Status AccumulateConfusionByRange(const cv::Mat& gt, const cv::Mat& pred, const cv::Mat& range_m,
                                  const ConfusionOptions& options, RangeConfusion* bins);

}  // namespace roughlabel::evaluation
