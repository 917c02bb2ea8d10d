#include "roughlabel/evaluation/range_confusion.h"

#include <limits>
#include <string>

namespace roughlabel::evaluation {

RangeConfusion MakeRangeConfusion(int num_classes) {
  RangeConfusion bins;
  for (ConfusionMatrix& m : bins) m = ConfusionMatrix(num_classes);
  return bins;
}

Status AccumulateConfusionByRange(const cv::Mat& gt, const cv::Mat& pred, const cv::Mat& range_m,
                                  const ConfusionOptions& options, RangeConfusion* bins) {
  CHECK(bins != nullptr);
  if (range_m.type() != CV_32FC1) {
    return Status::Error("range truth is not a single-channel float image (CV_32FC1)");
  }
  if (range_m.size() != gt.size()) {
    return Status::Error("range truth is " + std::to_string(range_m.cols) + "x" +
                         std::to_string(range_m.rows) + ", the ground truth " +
                         std::to_string(gt.cols) + "x" + std::to_string(gt.rows));
  }
  const int ignore = options.EffectiveIgnore();
  if (ignore > std::numeric_limits<uint16_t>::max()) {
    return Status::Error("ignore value " + std::to_string(ignore) +
                         " does not fit a 16-bit class image; per-range scores need <= 65535");
  }
  // The ground truth once per bin with every pixel outside the bin set to the ignore value:
  // AccumulateConfusion then applies its own rules unchanged (and validates the images).
  cv::Mat gt16;
  gt.convertTo(gt16, CV_16U);
  for (int b = 0; b < kFootprintBins; ++b) {
    cv::Mat in_bin = gt16.clone();
    for (int r = 0; r < range_m.rows; ++r) {
      const float* z = range_m.ptr<float>(r);
      uint16_t* g = in_bin.ptr<uint16_t>(r);
      for (int c = 0; c < range_m.cols; ++c) {
        if (FootprintBin(z[c]) != b) g[c] = static_cast<uint16_t>(ignore);
      }
    }
    const auto counts = AccumulateConfusion(in_bin, pred, options, &(*bins)[b]);
    if (!counts.ok()) return counts.status();
  }
  return Status::Ok();
}

}  // namespace roughlabel::evaluation
