// Rectification of a distorted camera's images (issue 18): every image and depth image is
// resampled once, as it is read, into the pinhole camera the session uses (CameraInfo's P, or
// K), so that projection, the labeler, point-to-plane and the calibration front end all work
// on rectified pixels, and the label images line up with the rectified images written beside
// them (docs/decisions.md). For a rectified pixel (u, v):
//   x = ((u - cx) / fx, (v - cy) / fy)           (the rectified camera; R = identity)
//   (u_raw, v_raw) = K_raw (Distort(lens, x), 1)  (lens_distortion.h)
// Images are sampled bilinearly, depth at the nearest raw pixel (depth is not averaged across
// edges); what falls outside the raw image is 0 (images) or NaN (depth). Pure: images in and
// out.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "roughlabel/core/camera.h"
#include "roughlabel/core/status.h"
#include "roughlabel/geometry/lens_distortion.h"

namespace roughlabel::geometry {

class ImageRectifier {
 public:
  // `raw_K`: the distorted camera's intrinsics (CameraInfo K), `raw_width` x `raw_height` its
  // image size; `rectified`: the camera the session uses (its size is the output size).
  // Errors: an invalid lens (LensDistortion::Check), a non-positive focal length or size.
  static StatusOr<ImageRectifier> Create(const Eigen::Matrix3d& raw_K, const LensDistortion& lens,
                                         int raw_width, int raw_height,
                                         const PinholeCamera& rectified);

  // The raw pixel that rectified pixel (u, v) samples (the equations above).
  Eigen::Vector2d RawPixel(double u, double v) const;
  // Rectified images. An input whose size is not the raw size is returned unchanged (callers
  // check sizes against the camera and report the mismatch).
  cv::Mat RectifyImage(const cv::Mat& raw) const;
  cv::Mat RectifyDepth(const cv::Mat& raw_depth) const;  // CV_32FC1, NaN outside

  const PinholeCamera& rectified() const { return rectified_; }
  const LensDistortion& lens() const { return lens_; }
  // Share of rectified pixels whose raw pixel lies inside the raw image (1 for a barrel lens
  // rectified to its own K; less when P zooms out).
  double covered_fraction() const { return covered_fraction_; }

 private:
  ImageRectifier() = default;
  Eigen::Matrix3d raw_K_ = Eigen::Matrix3d::Identity();
  LensDistortion lens_;
  int raw_width_ = 0, raw_height_ = 0;
  PinholeCamera rectified_;
  cv::Mat map_x_, map_y_;          // CV_32FC1, raw pixel of each rectified pixel
  cv::Mat fixed_xy_, fixed_frac_;  // the same as fixed-point maps (bilinear remap)
  double covered_fraction_ = 0.0;
};

}  // namespace roughlabel::geometry
