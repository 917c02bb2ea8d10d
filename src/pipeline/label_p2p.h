// Point-to-plane labels on the IMU label mask (SPEC §7, §10) for `roughlabel label --p2p`.
// Internal to the label pipeline.
#pragma once

#include <opencv2/core.hpp>

#include "roughlabel/core/status.h"
#include "roughlabel/geometry/camera_projection.h"
#include "roughlabel/pipeline/label_session.h"

namespace roughlabel::pipeline {

struct P2PLabels {
  cv::Mat distance_m;  // CV_32FC1, NaN where there is no value
  cv::Mat classes;     // CV_8UC1, Table 3.2 classes, `no_information` elsewhere
  int valued_pixels = 0;
};

// Checks the --p2p options (mode, radius) before any frame is read.
Status ValidateP2POptions(const LabelOptions& options);

// Query pixels: `labeled` (CV_8UC1, nonzero = IMU-labeled). Neighbours: the labeled pixels
// or, with P2PNeighbors::kAllValid, every valid depth pixel. Intrinsics from P.
StatusOr<P2PLabels> ComputeP2PLabels(const cv::Mat& depth_m, const PinholeCamera& camera,
                                     const cv::Mat& labeled, int no_information,
                                     const LabelOptions& options);

}  // namespace roughlabel::pipeline
