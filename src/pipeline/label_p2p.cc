#include "label_p2p.h"

#include <cmath>

namespace roughlabel::pipeline {

StatusOr<P2PSettings> ParseP2PSettings(const LabelOptions& options) {
  P2PSettings s;
  s.roughness.radius_m = options.p2p_radius_m;
  auto mode = pointcloud::ParseP2PMode(options.p2p_mode);
  if (!mode.ok()) return mode.status().WithContext("--p2p");
  s.roughness.mode = *mode;
  s.roughness.include_query = options.p2p_include_query;
  s.roughness.num_threads = options.threads;
  ROUGHLABEL_RETURN_IF_ERROR(s.roughness.Check());
  s.neighbors = options.p2p_neighbors;
  return s;
}

StatusOr<P2PLabels> ComputeP2PLabels(const cv::Mat& depth_m, const PinholeCamera& camera,
                                     const cv::Mat& labeled, int no_information,
                                     const P2PSettings& settings) {
  cv::Mat neighbours = labeled;
  if (settings.neighbors == P2PNeighbors::kAllValid) {
    neighbours = cv::Mat(labeled.size(), CV_8UC1, cv::Scalar(255));
  }
  P2PLabels out;
  ROUGHLABEL_ASSIGN_OR_RETURN(
      out.distance_m, pointcloud::ComputeOrganizedRoughness(depth_m, camera, labeled, neighbours,
                                                            settings.roughness));
  out.classes = cv::Mat(labeled.size(), CV_8UC1, cv::Scalar(no_information));
  for (int row = 0; row < labeled.rows; ++row) {
    const float* d = out.distance_m.ptr<float>(row);
    const uint8_t* m = labeled.ptr<uint8_t>(row);
    uint8_t* c = out.classes.ptr<uint8_t>(row);
    for (int col = 0; col < labeled.cols; ++col) {
      if (!m[col] || std::isnan(d[col])) continue;
      const int k = pointcloud::P2PClass(d[col]);
      if (k < 0) continue;
      c[col] = static_cast<uint8_t>(k);
      ++out.valued_pixels;
    }
  }
  return out;
}

}  // namespace roughlabel::pipeline
