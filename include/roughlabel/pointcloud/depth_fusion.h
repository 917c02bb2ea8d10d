// Depth fusion for point-to-plane labels (issue 20 part 1): the depth images of neighbouring
// frames, moved into one target frame's camera by known poses, averaged per target pixel with
// inverse-variance weights of a stereo noise model, sigma(z) = sigma_at_1m_m * z^2. Pure: plain
// images and poses in, one fused depth image out (organized, so that the exact point-to-plane
// roughness of roughness.h runs on it unchanged).
//
// Per target pixel p (only where `region` is nonzero):
//  - samples: the target's own depth z_t(p) (if valid) and every neighbour view's valid pixel
//    whose point, moved by `target_from_view`, lies in front of the target camera and projects
//    (rounded to the nearest pixel) onto p; a neighbour pixel farther than max_range_m from its
//    own camera is not used;
//  - the reference depth z_ref(p) is z_t(p), or, where the target has no depth, the smallest
//    sample depth at p (the surface nearest the camera);
//  - a sample of depth z (in the target camera) from a view where it was seen at range z_s is
//    kept when |z - z_ref| <= gate_sigmas * sqrt(sigma(z_ref)^2 + sigma(z_s)^2) + min_gate_m
//    (it is the same surface, not something behind or in front of it);
//  - with `align` and a ground normal n, each view's pose is first corrected against the
//    target's own depth: point-to-plane residuals n . (p - q) of the view's points p and the
//    target's points q on the same pixels, fitted by weighted least squares with the two
//    rotations perpendicular to n and the shift along n (the pitch, roll and height a planar
//    path pose does not have); then the view is projected with the corrected pose;
//  - fused z(p) = sum w z / sum w over the kept samples, w = 1 / sigma(z_s)^2: a surface seen up
//    close by a later frame dominates what the target saw of it from far away.
// NaN where there is no kept sample (and outside the region).
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

#include "roughlabel/core/camera.h"
#include "roughlabel/core/status.h"

namespace roughlabel::pointcloud {

struct DepthFusionOptions {
  // Stereo depth noise at 1 m (m): sigma_disparity / (f B); the simulator's 0.15 px,
  // f = 600 px, B = 0.21 m give 0.00119 m (sigma 0.12 m at 10 m).
  double sigma_at_1m_m = 0.15 / (600.0 * 0.21);
  double max_range_m = 20.0;  // neighbour pixels farther from their camera are not used
  double gate_sigmas = 3.0;
  double min_gate_m = 0.05;
  // Align each view to the target's own depth before fusing (see FuseDepth), from at least
  // min_align_samples pairs on every align_step-th row and column; ground_normal is the
  // ground's up direction in the camera frame (zero: no alignment).
  bool align = true;
  int min_align_samples = 200;
  int align_step = 4;
  Eigen::Vector3d ground_normal = Eigen::Vector3d::Zero();

  // sigma_at_1m_m in (0, 1] m, max_range_m in (0, 1000] m, gate_sigmas in (0, 100],
  // min_gate_m in [0, 10] m.
  Status Check() const;
};

inline double DepthSigma(double z_m, const DepthFusionOptions& o) {
  return o.sigma_at_1m_m * z_m * z_m;
}

struct DepthView {
  cv::Mat depth_m;                     // CV_32FC1, the target's size, valid = finite and > 0
  Eigen::Isometry3d target_from_view;  // moves a point of this view's camera into the target's
};

struct FusedDepth {
  cv::Mat depth_m;        // CV_32FC1, NaN where there is no value
  int64_t samples = 0;    // kept samples from the neighbour views (not the target's own)
  int pixels_filled = 0;  // region pixels with a value where the target itself had no depth
  int views_aligned = 0;  // views whose alignment was fitted and applied
};

// `target_depth` CV_32FC1 of the camera's size, `region` CV_8UC1 of the same size. Errors:
// empty, mistyped or mis-sized images, a camera that is not valid, bad options.
StatusOr<FusedDepth> FuseDepth(const cv::Mat& target_depth, const PinholeCamera& camera,
                               const cv::Mat& region, const std::vector<DepthView>& views,
                               const DepthFusionOptions& options);

}  // namespace roughlabel::pointcloud
