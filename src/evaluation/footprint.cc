#include "roughlabel/evaluation/footprint.h"

#include <cmath>
#include <cstdio>

namespace roughlabel::evaluation {

std::string FootprintBinName(int bin) {
  static const char* const kNames[kFootprintBins] = {"0-5", "5-10", "10-20", ">20"};
  return bin >= 0 && bin < kFootprintBins ? kNames[bin] : "?";
}

int FootprintBin(double range_m) {
  if (!(range_m >= 0.0)) return -1;  // NaN too
  for (int b = kFootprintBins - 1; b >= 0; --b) {
    if (range_m >= kFootprintBinLowM[b]) return b;
  }
  return -1;
}

FootprintCell& FootprintCell::operator+=(const FootprintCell& o) {
  labeled += o.labeled;
  labeled_on_path += o.labeled_on_path;
  driven += o.driven;
  driven_labeled += o.driven_labeled;
  return *this;
}

std::optional<double> FootprintCell::precision() const {
  if (labeled == 0) return std::nullopt;
  return static_cast<double>(labeled_on_path) / labeled;
}

std::optional<double> FootprintCell::recall() const {
  if (driven == 0) return std::nullopt;
  return static_cast<double>(driven_labeled) / driven;
}

FootprintCell FootprintCounts::All() const {
  FootprintCell all;
  for (const FootprintCell& c : bins) all += c;
  return all;
}

Status AccumulateFootprint(const cv::Mat& label_value, const cv::Mat& distance_m,
                           const cv::Mat& range_m, double half_width_m, FootprintCounts* counts) {
  if (label_value.type() != CV_32FC1 || distance_m.type() != CV_32FC1 ||
      range_m.type() != CV_32FC1) {
    return Status::Error(
        "footprint images must be single-channel float32 (labels_imu_value, "
        "truth/footprint, truth/range)");
  }
  if (label_value.size() != distance_m.size() || range_m.size() != distance_m.size()) {
    return Status::Error("label " + std::to_string(label_value.cols) + "x" +
                         std::to_string(label_value.rows) + " and footprint truth " +
                         std::to_string(distance_m.cols) + "x" + std::to_string(distance_m.rows) +
                         " differ in size; label the session with its own camera");
  }
  for (int v = 0; v < label_value.rows; ++v) {
    const float* label = label_value.ptr<float>(v);
    const float* distance = distance_m.ptr<float>(v);
    const float* range = range_m.ptr<float>(v);
    for (int u = 0; u < label_value.cols; ++u) {
      const bool labeled = !std::isnan(label[u]);
      const int bin = FootprintBin(range[u]);
      if (bin < 0 || std::isnan(distance[u])) {
        if (labeled) ++counts->labeled_unscored;
        continue;
      }
      FootprintCell& cell = counts->bins[bin];
      const bool driven = distance[u] <= half_width_m;
      if (labeled) {
        ++cell.labeled;
        if (driven) ++cell.labeled_on_path;
      }
      if (driven) {
        ++cell.driven;
        if (labeled) ++cell.driven_labeled;
      }
    }
  }
  ++counts->images;
  return Status::Ok();
}

std::string FormatFootprintTable(const FootprintCounts& counts, double vehicle_width_m) {
  auto ratio = [](const std::optional<double>& x) {
    char buffer[16];
    if (!x) return std::string("     -");
    std::snprintf(buffer, sizeof(buffer), "%6.3f", *x);
    return std::string(buffer);
  };
  char line[160];
  std::snprintf(line, sizeof(line),
                "footprint (vehicle width %.2f m: a pixel is on the driven path within %.2f m of "
                "its centreline), %d images\n",
                vehicle_width_m, 0.5 * vehicle_width_m, counts.images);
  std::string out = line;
  out += "range m   precision  recall   labeled  on_path    driven  driven_labeled\n";
  auto row = [&](const std::string& name, const FootprintCell& c) {
    std::snprintf(line, sizeof(line), "%-8s  %s     %s  %8lld %8lld %9lld %15lld\n", name.c_str(),
                  ratio(c.precision()).c_str(), ratio(c.recall()).c_str(),
                  static_cast<long long>(c.labeled), static_cast<long long>(c.labeled_on_path),
                  static_cast<long long>(c.driven), static_cast<long long>(c.driven_labeled));
    out += line;
  };
  for (int b = 0; b < kFootprintBins; ++b) row(FootprintBinName(b), counts.bins[b]);
  row("all", counts.All());
  std::snprintf(line, sizeof(line),
                "labeled pixels without truth (sky, above the truth rows): %lld\n",
                static_cast<long long>(counts.labeled_unscored));
  return out + line;
}

}  // namespace roughlabel::evaluation
