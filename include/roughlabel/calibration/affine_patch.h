// Affine patch alignment for the calibration's front end: a feature's appearance at first
// sight (the template) is aligned to each later image with an affine warp and an additive
// brightness offset, by the inverse-compositional Lucas-Kanade algorithm (Baker & Matthews,
// "Lucas-Kanade 20 Years On", IJCV 2004, §3.2). Frame-to-frame translation-only KLT drifts
// as a ground patch expands and shears while the robot drives towards it; aligning against
// the first sight with the patch's deformation modelled removes both the drift and the
// deformation bias. Pure: images in, positions out.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "roughlabel/core/status.h"

namespace roughlabel::calibration {

struct AffinePatchOptions {
  int radius_px = 7;  // template of (2r + 1)² pixels
  int max_iterations = 30;
  // Stop when the update moves every template corner by less than this (px).
  double epsilon_px = 1e-3;
  // Accept an alignment only when the zero-mean normalised cross-correlation of the
  // template and the warped image is at least this.
  double min_ncc = 0.8;
  // A template is re-taken from the current image when the warp has scaled it beyond this
  // factor (either singular value of its linear part, or its inverse): far beyond, the image
  // holds detail the template never saw.
  double max_scale = 1.4;

  Status Check() const;
};

// x_image = A x + t for template coordinates x relative to the template centre.
struct AffineWarp {
  Eigen::Matrix2d linear = Eigen::Matrix2d::Identity();
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();
};

enum class AlignFailure { kNone, kOutsideImage, kNotConverged, kLowCorrelation };

class AffinePatch {
 public:
  AffinePatch() = default;
  // Template from `image` (CV_32FC1) centred on `center_px` (sub-pixel allowed; bilinear).
  // False when the template does not fit in the image or has no texture.
  bool Reset(const cv::Mat& image, const Eigen::Vector2d& center_px,
             const AffinePatchOptions& options);
  // Aligns the template to `image` (CV_32FC1), starting from the current linear part with the
  // centre moved to `initial_center_px`. On success the warp is updated and true returned;
  // otherwise the warp is left as it was.
  bool Align(const cv::Mat& image, const Eigen::Vector2d& initial_center_px);
  Eigen::Vector2d center() const { return warp_.translation; }
  const AffineWarp& warp() const { return warp_; }
  bool valid() const { return !template_.empty(); }
  // Whether the warp's scale has left [1 / max_scale, max_scale].
  bool NeedsNewTemplate() const;
  AlignFailure last_failure() const { return last_failure_; }
  double last_ncc() const { return last_ncc_; }

 private:
  AffinePatchOptions options_;
  AffineWarp warp_;
  std::vector<float> template_;                  // (2r + 1)², row-major, mean removed
  std::vector<Eigen::Matrix<float, 7, 1>> sd_;   // steepest-descent rows [∇T ∂W/∂p, 1]
  Eigen::Matrix<double, 7, 7> hessian_inverse_;  // (Σ sd sdᵀ)⁻¹
  double template_norm_ = 0.0;                   // sqrt(Σ T²)
  double last_ncc_ = 0.0;
  AlignFailure last_failure_ = AlignFailure::kNone;
};

// Bilinear sample of a CV_32FC1 image; false outside [0, cols - 1] x [0, rows - 1] or when
// the image is narrower or shorter than 2 pixels.
bool SampleBilinear(const cv::Mat& image, double x, double y, float* value);

}  // namespace roughlabel::calibration
