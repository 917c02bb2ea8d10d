#include "label_p2p.h"

#include <cmath>

#include "roughlabel/pointcloud/roughness.h"

namespace roughlabel::pipeline {
namespace {

StatusOr<pointcloud::RoughnessOptions> RoughnessOptionsFrom(const LabelOptions& options) {
  pointcloud::RoughnessOptions r;
  r.radius_m = options.p2p_radius_m;
  ROUGHLABEL_ASSIGN_OR_RETURN(r.mode, pointcloud::ParseP2PMode(options.p2p_mode));
  r.include_query = options.p2p_include_query;
  r.num_threads = options.threads;
  ROUGHLABEL_RETURN_IF_ERROR(pointcloud::ValidateRoughnessOptions(r));
  return r;
}

}  // namespace

Status ValidateP2POptions(const LabelOptions& options) {
  const auto r = RoughnessOptionsFrom(options);
  return r.ok() ? Status::Ok() : r.status().WithContext("--p2p");
}

StatusOr<P2PLabels> ComputeP2PLabels(const cv::Mat& depth_m, const PinholeCamera& camera,
                                     const cv::Mat& labeled, int no_information,
                                     const LabelOptions& options) {
  ROUGHLABEL_ASSIGN_OR_RETURN(const pointcloud::RoughnessOptions r, RoughnessOptionsFrom(options));
  cv::Mat neighbours = labeled;
  if (options.p2p_neighbors == P2PNeighbors::kAllValid) {
    neighbours = cv::Mat(labeled.size(), CV_8UC1, cv::Scalar(255));
  }
  P2PLabels out;
  ROUGHLABEL_ASSIGN_OR_RETURN(out.distance_m, pointcloud::ComputeOrganizedRoughness(
                                                  depth_m, camera, labeled, neighbours, r));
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
