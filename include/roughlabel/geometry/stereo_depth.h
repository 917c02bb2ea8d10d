// Depth from a rectified stereo pair (issue 18): OpenCV's semi-global matcher
// (cv::StereoSGBM) on the left and right images, disparity d (px) -> metric depth along the
// left camera's optical axis
//   z = fx * B / d                                  (fx in px, B = baseline_m in m)
// with B from the right camera's projection matrix P_right (ROS CameraInfo convention for a
// horizontal pair: P_right[0][3] = -fx * B). Invalid disparities (no match, failed left-right
// or uniqueness check, removed speckle, d <= 0) and depths outside [min, max] range are NaN,
// as a depth topic's invalid pixels (SPEC §2). Both images must already be rectified into the
// same pinhole camera (frame_rectification does that at read). Pure: images in and out.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>

#include "roughlabel/core/status.h"

namespace roughlabel::geometry {

struct StereoMatcherOptions {
  // The nearest range to match (m): sets the disparity search to numDisparities =
  // ceil(fx B / min_range_m) rounded up to a multiple of 16 (SGBM's requirement). The label
  // rows of the default rig start ~2.7 m ahead; 1.5 m leaves room for pitch and bumps.
  double min_range_m = 1.5;
  // Depth beyond this is NaN (the depth topic's --depth_max_range_m): a disparity of a few px
  // is mostly its 1/16 px quantisation and matching noise.
  double max_range_m = 40.0;
  int block_size_px = 5;        // odd, 1..11: SAD window (SGBM's blockSize)
  int uniqueness_percent = 10;  // best cost must beat the second best by this margin
  int speckle_window_px = 100;  // connected regions smaller than this (px) are removed ...
  int speckle_range_px = 2;     // ... when their disparity varies by at most this (px)
  int disp12_max_diff_px = 1;   // left-right consistency: max |d_left - d_right| (px)
  int pre_filter_cap = 31;      // clip of the x-derivative prefilter (SGBM's preFilterCap)
  // Smoothness penalties P1 = p1_factor * block^2, P2 = p2_factor * block^2 (one grey
  // channel; OpenCV's documented choice 8 / 32 per channel).
  int p1_factor = 8;
  int p2_factor = 32;
  // "sgbm" (5 paths, OpenCV's MODE_SGBM), "hh" (8 paths, MODE_HH: more memory), "3way"
  // (MODE_SGBM_3WAY: faster).
  std::string mode = "sgbm";

  // Ranges > 0 and ordered, block odd in 1..11, percentages and windows >= 0, a known mode.
  Status Check() const;
};

// B (m) from the right camera's 3x4 P: -P(0, 3) / P(0, 0). Error (saying what to fix) when
// P(0, 0) is not positive or B is not positive (a P without the baseline, or a left/right
// swap).
StatusOr<double> BaselineFromRightProjection(const Eigen::Matrix<double, 3, 4>& P_right);

// The disparity search for `options.min_range_m`: a multiple of 16, at least 16.
int NumDisparitiesFor(double fx_px, double baseline_m, double min_range_m);

// z = fx B / d (m); NaN for d <= 0 or non-finite, or z outside [min_range_m, max_range_m].
float DepthFromDisparity(double disparity_px, double fx_px, double baseline_m, double min_range_m,
                         double max_range_m);

// SGBM's fixed-point disparity (CV_16SC1, 1/16 px) -> CV_32FC1 depth (m, NaN invalid).
cv::Mat DepthFromFixedPointDisparity(const cv::Mat& disparity_16ths, double fx_px,
                                     double baseline_m, double min_range_m, double max_range_m);

// Depth (CV_32FC1, m, NaN invalid) of the left image's pixels. `left` and `right`: CV_8UC3
// (RGB) or CV_8UC1, the same size and type. Errors: sizes or types differ, empty images, a
// non-positive fx or baseline, invalid options.
StatusOr<cv::Mat> ComputeStereoDepth(const cv::Mat& left, const cv::Mat& right, double fx_px,
                                     double baseline_m, const StereoMatcherOptions& options);

}  // namespace roughlabel::geometry
