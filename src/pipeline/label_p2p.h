// Point-to-plane labels on the IMU label mask (SPEC §7, §10) for `roughlabel label --p2p`.
// Internal to the label pipeline.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "roughlabel/core/camera.h"
#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"
#include "roughlabel/pipeline/label_session.h"
#include "roughlabel/pointcloud/depth_fusion.h"
#include "roughlabel/pointcloud/roughness.h"
#include "roughlabel/trajectory/dead_reckoning.h"

namespace roughlabel::pipeline {

// The --p2p options, parsed and checked once before any frame is read.
struct P2PSettings {
  pointcloud::RoughnessOptions roughness;
  P2PNeighbors neighbors = P2PNeighbors::kLabeled;
  // Set when depth fusion runs (P2PFusionActive): the window and the noise model.
  struct Fusion {
    int frames_before = 0, frames_after = 12;
    int frame_step = 2;       // every frame_step-th frame of the window (k +- step, 2 step, ...)
    int neighbor_stride = 2;  // neighbours: the fused depth on every stride-th row and column
    pointcloud::DepthFusionOptions depth;
  };
  std::optional<Fusion> fusion;
};

// From LabelOptions' p2p_* fields (num_threads = options.threads); errors name --p2p.
StatusOr<P2PSettings> ParseP2PSettings(const LabelOptions& options);

struct P2PLabels {
  cv::Mat distance_m;  // CV_32FC1, NaN where there is no value
  cv::Mat classes;     // CV_8UC1, Table 3.2 classes, `no_information` elsewhere
  int valued_pixels = 0;
};

// Depth fusion's noise model from the camera's fx (sigma_at_1m = disparity noise / (fx B)).
Status SetP2PCamera(const LabelOptions& options, const PinholeCamera& camera,
                    P2PSettings* settings);

// Query pixels: `labeled` (CV_8UC1, nonzero = IMU-labeled). Neighbours: the labeled pixels
// or, with P2PNeighbors::kAllValid, every valid depth pixel.
// With `views` (depth fusion): the roughness runs on FuseDepth(depth_m, views) over the
// neighbour region instead of depth_m; `fused` (if not null) gets the fusion's counts.
StatusOr<P2PLabels> ComputeP2PLabels(const cv::Mat& depth_m, const PinholeCamera& camera,
                                     const cv::Mat& labeled, int no_information,
                                     const P2PSettings& settings,
                                     const std::vector<pointcloud::DepthView>* views = nullptr,
                                     pointcloud::FusedDepth* fused = nullptr);

// The world_from_robot pose of a frame on the planar path (SPEC §4: x, y, heading; the robot
// origin path_height above the ground, z up), at the corrected camera stamp `t_s`: linear
// between path[start - 1] and path[start] (StartIndex's bracketing samples; heading along the
// shorter arc), path[start] when t_s is outside them (or with index sync, `interpolate` false).
Eigen::Isometry3d WorldFromRobotAt(const Path& path, int start, double t_s, bool interpolate);

}  // namespace roughlabel::pipeline
