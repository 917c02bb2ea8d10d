// Accuracy of stereo depth on a simulated session (issue 18): for a session made with
// `simulate --depth_output stereo|both`, the depth `label` computes from the stereo pair
// (pipeline stereo_frames: rectify, SGBM, z = fx B / d) and, when the bag has it, the depth
// topic, each against the noise-free camera z of truth/range/ (the label rows' ground pixels),
// by true range: median and 90th percentile of |z - z_true| and the share of truth pixels
// with a valid depth. Errors are binned in 1 mm steps (quantiles exact to 1 mm), so memory
// does not grow with the session.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "roughlabel/core/status.h"
#include "roughlabel/evaluation/footprint.h"
#include "roughlabel/geometry/stereo_depth.h"

namespace roughlabel::pipeline {

inline std::vector<double> EvaluateRangeEdgesM() {
  std::vector<double> edges(evaluation::kFootprintBinLowM.begin(),
                            evaluation::kFootprintBinLowM.end());
  edges.push_back(1e9);
  return edges;
}

struct StereoAccuracyOptions {
  std::string session_dir;  // a `simulate` output: session.bag, truth/rig.yaml, truth/range/
  std::string rig_path;     // "" = session_dir/truth/rig.yaml
  // True z bins (m): evaluate's range bins (evaluation/footprint.h), the last one open.
  std::vector<double> range_edges_m = EvaluateRangeEdgesM();
  geometry::StereoMatcherOptions matcher;
  int max_frames = 0;  // 0 = every frame
};

struct RangeBinAccuracy {
  double min_m = 0.0, max_m = 0.0;  // [min, max) of the true z
  int64_t truth_pixels = 0;         // label-row pixels with a true z in the bin
  int64_t valid_pixels = 0;         // of those, with a valid (finite) depth
  double median_abs_error_m = 0.0;  // over the valid ones (NaN when none)
  double p90_abs_error_m = 0.0;
  double valid_fraction() const {
    return truth_pixels > 0 ? static_cast<double>(valid_pixels) / truth_pixels : 0.0;
  }
};

struct DepthAccuracy {
  std::string source;  // "stereo /camera/right/... (B ...)" or "depth topic /camera/depth"
  std::vector<RangeBinAccuracy> bins;
};

struct StereoAccuracyReport {
  int frames = 0;
  DepthAccuracy stereo;
  bool has_depth_topic = false;
  DepthAccuracy depth_topic;
};

// Errors: no session files, a rig without a right image, the stereo errors of
// stereo_frames.h (right topic missing in the bag, no baseline, not a rectified pair).
StatusOr<StereoAccuracyReport> MeasureStereoAccuracy(const StereoAccuracyOptions& options);

// A Markdown table: one row per source and range bin.
std::string FormatStereoAccuracy(const StereoAccuracyReport& report);

}  // namespace roughlabel::pipeline
