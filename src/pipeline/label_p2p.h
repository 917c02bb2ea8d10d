// Point-to-plane labels on the IMU label mask (SPEC §7, §10) for `roughlabel label --p2p`.
// Internal to the label pipeline.
#pragma once

#include <opencv2/core.hpp>

#include "roughlabel/core/camera.h"
#include "roughlabel/core/status.h"
#include "roughlabel/pipeline/label_session.h"
#include "roughlabel/pointcloud/roughness.h"

namespace roughlabel::pipeline {

// The --p2p options, parsed and checked once before any frame is read.
struct P2PSettings {
  pointcloud::RoughnessOptions roughness;
  P2PNeighbors neighbors = P2PNeighbors::kLabeled;
};

// From LabelOptions' p2p_* fields (num_threads = options.threads); errors name --p2p.
StatusOr<P2PSettings> ParseP2PSettings(const LabelOptions& options);

struct P2PLabels {
  cv::Mat distance_m;  // CV_32FC1, NaN where there is no value
  cv::Mat classes;     // CV_8UC1, Table 3.2 classes, `no_information` elsewhere
  int valued_pixels = 0;
};

// Query pixels: `labeled` (CV_8UC1, nonzero = IMU-labeled). Neighbours: the labeled pixels
// or, with P2PNeighbors::kAllValid, every valid depth pixel.
StatusOr<P2PLabels> ComputeP2PLabels(const cv::Mat& depth_m, const PinholeCamera& camera,
                                     const cv::Mat& labeled, int no_information,
                                     const P2PSettings& settings);

}  // namespace roughlabel::pipeline
