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
  if (P2PFusionActive(options)) {
    P2PSettings::Fusion f;
    f.frames_before = options.p2p_fusion_frames_before;
    f.frames_after = options.p2p_fusion_frames_after;
    f.neighbor_stride = options.p2p_fusion_neighbor_stride;
    f.frame_step = options.p2p_fusion_frame_step;
    // sigma_at_1m_m needs the camera's fx: set by SetP2PCamera.
    f.depth.max_range_m = options.p2p_fusion_max_range_m;
    f.depth.gate_sigmas = options.p2p_fusion_gate_sigmas;
    ROUGHLABEL_RETURN_IF_ERROR(f.depth.Check());
    s.fusion = f;
  }
  return s;
}

Status SetP2PCamera(const LabelOptions& options, const PinholeCamera& camera,
                    P2PSettings* settings) {
  if (!settings->fusion) return Status::Ok();
  settings->fusion->depth.sigma_at_1m_m =
      options.p2p_disparity_noise_px / (camera.fx * options.p2p_stereo_baseline_m);
  return settings->fusion->depth.Check().WithContext("--p2p_disparity_noise_px / (fx " +
                                                     std::to_string(camera.fx) +
                                                     " px * --p2p_stereo_baseline_m)");
}

StatusOr<P2PLabels> ComputeP2PLabels(const cv::Mat& depth_m, const PinholeCamera& camera,
                                     const cv::Mat& labeled, int no_information,
                                     const P2PSettings& settings,
                                     const std::vector<pointcloud::DepthView>* views,
                                     pointcloud::FusedDepth* fused) {
  cv::Mat neighbours = labeled;
  if (settings.neighbors == P2PNeighbors::kAllValid) {
    neighbours = cv::Mat(labeled.size(), CV_8UC1, cv::Scalar(255));
  }
  P2PLabels out;
  cv::Mat depth = depth_m;
  if (views != nullptr && settings.fusion) {
    auto f = pointcloud::FuseDepth(depth_m, camera, neighbours, *views, settings.fusion->depth);
    if (!f.ok()) return f.status().WithContext("depth fusion");
    depth = f->depth_m;
    if (fused != nullptr) *fused = *f;
    // The fused surface as neighbours on a lattice of every stride-th row and column: the
    // queries stay every labeled pixel, each exact against that cloud.
    const int stride = settings.fusion->neighbor_stride;
    if (stride > 1) {
      cv::Mat lattice(neighbours.size(), CV_8UC1, cv::Scalar(0));
      for (int row = 0; row < lattice.rows; row += stride) {
        const uint8_t* n = neighbours.ptr<uint8_t>(row);
        uint8_t* l = lattice.ptr<uint8_t>(row);
        for (int col = 0; col < lattice.cols; col += stride) l[col] = n[col];
      }
      neighbours = lattice;
    }
  }
  ROUGHLABEL_ASSIGN_OR_RETURN(
      out.distance_m, pointcloud::ComputeOrganizedRoughness(depth, camera, labeled, neighbours,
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

namespace roughlabel::pipeline {

Eigen::Isometry3d WorldFromRobotAt(const Path& path, int start, double t_s, bool interpolate) {
  const PathSample& b = path[start];
  double x = b.x_m, y = b.y_m, theta = b.theta_rad;
  if (interpolate && start > 0) {
    const PathSample& a = path[start - 1];
    const double dt = b.t_s - a.t_s;
    if (dt > 0.0 && t_s >= a.t_s && t_s <= b.t_s) {
      const double w = (t_s - a.t_s) / dt;
      x = a.x_m + w * (b.x_m - a.x_m);
      y = a.y_m + w * (b.y_m - a.y_m);
      theta = a.theta_rad + w * std::remainder(b.theta_rad - a.theta_rad, 2.0 * M_PI);
    }
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0.0);
  return T;
}

}  // namespace roughlabel::pipeline
