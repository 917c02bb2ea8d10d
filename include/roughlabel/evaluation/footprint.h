// Footprint precision and recall (issue 20): did a label land on ground the vehicle drove
// over? Per pixel, the simulator's truth gives the seen ground point's distance to the driven
// centreline and its range (camera z). With half the vehicle width w/2:
//   precision = labeled pixels with distance <= w/2 / labeled pixels with a truth distance,
//   recall    = driven pixels (distance <= w/2) that have a label / driven pixels,
// both per range bin of the seen point: [0, 5), [5, 10), [10, 20), >= 20 m, and over all.
// Pure: images in, counts out.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "roughlabel/core/status.h"

namespace roughlabel::evaluation {

inline constexpr int kFootprintBins = 4;
// Lower edges of the range bins (m); the last bin is open.
inline constexpr std::array<double, kFootprintBins> kFootprintBinLowM = {0.0, 5.0, 10.0, 20.0};
std::string FootprintBinName(int bin);  // "0-5", "5-10", "10-20", ">20"
// The bin of a range, -1 for NaN or a negative range.
int FootprintBin(double range_m);

struct FootprintCell {
  int64_t labeled = 0;          // labeled pixels whose seen point has a truth distance
  int64_t labeled_on_path = 0;  // ... and lies within half the vehicle width of the path
  int64_t driven = 0;           // pixels (labeled or not) seeing driven ground
  int64_t driven_labeled = 0;   // ... that have a label
  FootprintCell& operator+=(const FootprintCell& o);
  std::optional<double> precision() const;  // nullopt when there is no labeled pixel
  std::optional<double> recall() const;     // nullopt when there is no driven pixel
};

struct FootprintCounts {
  std::array<FootprintCell, kFootprintBins> bins;
  int64_t labeled_unscored = 0;  // labeled pixels without truth (sky, above the truth rows)
  int images = 0;
  FootprintCell All() const;
};

// `label_value`: CV_32FC1, NaN = no label (a label folder's labels_imu_value); `distance_m`,
// `range_m`: CV_32FC1 truth (NaN = none, +inf = far from the path). Same sizes, else an error.
Status AccumulateFootprint(const cv::Mat& label_value, const cv::Mat& distance_m,
                           const cv::Mat& range_m, double half_width_m, FootprintCounts* counts);

// Table for people: one row per bin and "all": precision, recall, pixel counts.
std::string FormatFootprintTable(const FootprintCounts& counts, double vehicle_width_m);

}  // namespace roughlabel::evaluation
