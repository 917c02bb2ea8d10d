#include "roughlabel/labeling/occlusion.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "roughlabel/core/options_check.h"

namespace roughlabel::labeling {

Status OcclusionOptions::Check() const {
  ROUGHLABEL_CHECK_FIELD(NonNegative(tolerance_fraction) && tolerance_fraction < 1.0,
                         "tolerance_fraction", "in [0, 1)", tolerance_fraction);
  return AllNonNegative(
      {{"min_tolerance_m", min_tolerance_m}, {"tolerance_per_m2", tolerance_per_m2}});
}

double OcclusionTolerance(double range_m, const OcclusionOptions& o) {
  return std::max(
      {o.min_tolerance_m, o.tolerance_per_m2 * range_m * range_m, o.tolerance_fraction * range_m});
}

bool IsOccluded(double depth_m, double range_m, const OcclusionOptions& o) {
  if (!std::isfinite(depth_m) || depth_m <= 0.0 || !std::isfinite(range_m)) return false;
  return depth_m < range_m - OcclusionTolerance(range_m, o);
}

int ClearOccludedPixels(const cv::Mat& depth, const OcclusionOptions& o, int no_information,
                        LabelResult* labels) {
  CHECK_EQ(depth.type(), CV_32FC1);
  CHECK(depth.size() == labels->metric.size());
  CHECK(labels->range_m.size() == labels->metric.size());
  const bool categorical = !labels->classes.empty();
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  int cleared = 0;
  for (int v = 0; v < labels->metric.rows; ++v) {
    const float* z = labels->range_m.ptr<float>(v);
    const float* d = depth.ptr<float>(v);
    float* m = labels->metric.ptr<float>(v);
    uint8_t* c = categorical ? labels->classes.ptr<uint8_t>(v) : nullptr;
    double* t = labels->time_s.empty() ? nullptr : labels->time_s.ptr<double>(v);
    for (int u = 0; u < labels->metric.cols; ++u) {
      if (std::isnan(m[u]) || !IsOccluded(d[u], z[u], o)) continue;
      m[u] = kNaN;
      if (c != nullptr) c[u] = static_cast<uint8_t>(no_information);
      if (t != nullptr) t[u] = std::numeric_limits<double>::quiet_NaN();
      ++cleared;
    }
  }
  labels->labeled_pixels -= cleared;
  return cleared;
}

}  // namespace roughlabel::labeling
