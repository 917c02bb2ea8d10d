// The calibration's front end (OpenCV, SPEC §8): Shi-Tomasi corners tracked through the image
// stream with pyramidal Lucas-Kanade, a forward-backward check and a RANSAC fundamental-matrix
// test between consecutive frames; each feature carries the depth image's value at its pixel.
// It works on the images alone (RGB CV_8UC3 or mono CV_8UC1, depth CV_32FC1 metres, NaN
// invalid) and never on ground truth.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "roughlabel/calibration/affine_patch.h"
#include "roughlabel/core/camera.h"
#include "roughlabel/core/status.h"

namespace roughlabel::calibration {

struct FeatureTrackerOptions {
  int max_features = 250;
  double quality_level = 0.01;
  double min_distance_px = 15.0;
  int block_size = 7;
  int border_px = 8;
  int window_px = 15;
  int pyramid_levels = 3;
  // Lucas-Kanade stopping rule per pyramid level: this many iterations or a step below this.
  int klt_max_iterations = 50;
  double klt_epsilon_px = 0.001;
  double forward_backward_px = 1.0;
  // Refine each tracked position by aligning the feature's first-sight patch with an affine
  // warp (affine_patch.h): no frame-to-frame drift, and the ground patch's expansion and
  // shear are modelled instead of biasing a translation-only window. A failed alignment
  // falls back to the KLT position and takes a new template there.
  bool affine_refinement = true;
  AffinePatchOptions affine;
  // A refined position further than this from the KLT one (which passed the checks above)
  // is not used: a correlating neighbour in repetitive texture is a different point (px).
  double affine_max_shift_px = 1.0;
  // Threads for the affine alignments (0 = every core); the result does not depend on it.
  int threads = 0;
  double ransac_threshold_px = 1.0;
  double ransac_confidence = 0.999;
  // Depth at a feature: the 3x3 neighbourhood must be valid and agree within this fraction.
  double depth_consistency = 0.03;
  double max_depth_m = 40.0;

  // Every field within the range OpenCV and the checks above accept (NaN refused).
  Status Check() const;
};

struct FeaturePoint {
  int64_t track_id = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double depth_m = 0.0;  // NaN when invalid
};

struct TrackedFrame {
  int index = 0;
  double stamp_s = 0.0;  // camera clock
  std::vector<FeaturePoint> points;
};

struct FeatureTrackerStats {
  int frames = 0;
  int64_t detected = 0;
  int64_t tracked = 0;
  int64_t rejected_klt = 0;
  int64_t rejected_forward_backward = 0;
  int64_t rejected_ransac = 0;
  int64_t affine_refined = 0;        // positions refined by the affine alignment
  int64_t affine_failed = 0;         // ... where it failed (KLT position and a new template kept):
  int64_t affine_outside = 0;        //   the warped window left the image,
  int64_t affine_not_converged = 0;  // no convergence,
  int64_t affine_low_ncc = 0;        //   the patches did not correlate,
  int64_t affine_far_from_klt = 0;   //   it moved beyond affine_max_shift_px of the KLT,
  int64_t affine_no_template = 0;    //   or the feature had no template (border, no texture)
  int64_t affine_retemplated = 0;    // templates re-taken because the patch scaled too far
};

class FeatureTracker {
 public:
  explicit FeatureTracker(const FeatureTrackerOptions& options = {});
  // Tracks the previous frame's features into `image`, drops bad tracks, tops up with new
  // corners, and returns the frame's features. `depth` may be empty.
  TrackedFrame Process(const cv::Mat& image, const cv::Mat& depth, double stamp_s, int index);
  const FeatureTrackerStats& stats() const { return stats_; }

 private:
  // The previous frame's features tracked into `gray` (KLT, forward-backward check, RANSAC,
  // affine refinement) and appended to points, ids and patches.
  void TrackPrevious(const cv::Mat& gray, const cv::Mat& gray_f, std::vector<cv::Point2f>* points,
                     std::vector<int64_t>* ids, std::vector<AffinePatch>* patches);
  // New corners away from `points`, up to max_features.
  void TopUp(const cv::Mat& gray, const cv::Mat& gray_f, std::vector<cv::Point2f>* points,
             std::vector<int64_t>* ids, std::vector<AffinePatch>* patches);

  FeatureTrackerOptions options_;
  FeatureTrackerStats stats_;
  cv::Mat prev_gray_;
  std::vector<cv::Point2f> prev_points_;
  std::vector<int64_t> prev_ids_;
  std::vector<AffinePatch> prev_patches_;  // parallel to prev_points_ (affine_refinement)
  int64_t next_id_ = 0;
};

// Depth at a pixel (nearest), NaN unless its 3x3 neighbourhood is valid and consistent.
double SampleDepth(const cv::Mat& depth, const Eigen::Vector2d& pixel, double consistency,
                   double max_depth_m);

// cam_b_from_cam_a from the features of `a` with depth and their pixels in `b` (PnP with
// RANSAC). False when fewer than `min_inliers` agree.
bool RelativeCameraPose(const TrackedFrame& a, const TrackedFrame& b, const PinholeCamera& camera,
                        Eigen::Isometry3d* cam_b_from_cam_a, int* num_inliers,
                        int min_inliers = 15);

// The robot's yaw increment θ_b - θ_a implied by a camera motion, given robot_from_cam's
// rotation: robot_b_from_robot_a = R_rc C R_rc^T = Rz(-(θ_b - θ_a)).
double RobotYawIncrement(const Eigen::Matrix3d& cam_b_from_cam_a,
                         const Eigen::Matrix3d& robot_from_cam);

}  // namespace roughlabel::calibration
