#include "roughlabel/calibration/affine_patch.h"

#include <glog/logging.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "roughlabel/core/options_check.h"

namespace roughlabel::calibration {

Status AffinePatchOptions::Check() const {
  ROUGHLABEL_CHECK_FIELD(radius_px >= 2 && radius_px <= 30, "radius_px", "in 2..30", radius_px);
  ROUGHLABEL_CHECK_FIELD(InRange(max_iterations, 1, 1000), "max_iterations", "in 1..1000",
                         max_iterations);
  ROUGHLABEL_CHECK_FIELD(Positive(epsilon_px) && epsilon_px <= 100.0, "epsilon_px", "in (0, 100]",
                         epsilon_px);
  ROUGHLABEL_CHECK_FIELD(InRange(min_ncc, -1.0, 1.0), "min_ncc", "in [-1, 1]", min_ncc);
  ROUGHLABEL_CHECK_FIELD(max_scale > 1.0 && max_scale <= 100.0, "max_scale", "in (1, 100]",
                         max_scale);
  return Status::Ok();
}

bool SampleBilinear(const cv::Mat& image, double x, double y, float* value) {
  DCHECK_EQ(image.type(), CV_32FC1);
  if (image.cols < 2 || image.rows < 2) return false;
  if (!(x >= 0.0 && y >= 0.0 && x <= image.cols - 1 && y <= image.rows - 1)) return false;
  const int x0 = std::min(static_cast<int>(x), image.cols - 2);
  const int y0 = std::min(static_cast<int>(y), image.rows - 2);
  const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
  const float* r0 = image.ptr<float>(y0) + x0;
  const float* r1 = image.ptr<float>(y0 + 1) + x0;
  *value =
      (1.0f - ay) * ((1.0f - ax) * r0[0] + ax * r0[1]) + ay * ((1.0f - ax) * r1[0] + ax * r1[1]);
  return true;
}

bool AffinePatch::Reset(const cv::Mat& image, const Eigen::Vector2d& center_px,
                        const AffinePatchOptions& options) {
  CHECK_EQ(image.type(), CV_32FC1);
  CHECK_GE(options.radius_px, 1);
  options_ = options;
  template_.clear();
  sd_.clear();
  const int r = options.radius_px, n = 2 * r + 1, m = n + 2;  // m: with a gradient margin
  std::vector<float> t(m * m);
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < m; ++i) {
      if (!SampleBilinear(image, center_px.x() + i - r - 1, center_px.y() + j - r - 1,
                          &t[j * m + i])) {
        return false;
      }
    }
  }
  std::vector<float> patch(n * n);
  double mean = 0.0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) mean += patch[j * n + i] = t[(j + 1) * m + i + 1];
  }
  mean /= n * n;
  Eigen::Matrix<double, 7, 7> h = Eigen::Matrix<double, 7, 7>::Zero();
  std::vector<Eigen::Matrix<float, 7, 1>> sd(n * n);
  double norm2 = 0.0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int k = j * n + i;
      patch[k] -= static_cast<float>(mean);
      norm2 += patch[k] * patch[k];
      const float gx = 0.5f * (t[(j + 1) * m + i + 2] - t[(j + 1) * m + i]);
      const float gy = 0.5f * (t[(j + 2) * m + i + 1] - t[j * m + i + 1]);
      const float x = static_cast<float>(i - r), y = static_cast<float>(j - r);
      // ∇T ∂W/∂p for W(x; p) = [[1 + p0, p2], [p1, 1 + p3]] x + (p4, p5); the bias's is 1.
      sd[k] << gx * x, gy * x, gx * y, gy * y, gx, gy, 1.0f;
      h += sd[k].cast<double>() * sd[k].cast<double>().transpose();
    }
  }
  // No texture (or an edge only): the translation block is (near) singular.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(h.block<2, 2>(4, 4));
  if (!(eig.eigenvalues()(0) > 1e-3 * n * n)) return false;
  Eigen::FullPivLU<Eigen::Matrix<double, 7, 7>> lu(h);
  if (!lu.isInvertible()) return false;
  hessian_inverse_ = lu.inverse();
  template_ = std::move(patch);
  sd_ = std::move(sd);
  template_norm_ = std::sqrt(norm2);
  warp_ = AffineWarp();
  warp_.translation = center_px;
  return true;
}

bool AffinePatch::Align(const cv::Mat& image, const Eigen::Vector2d& initial_center_px) {
  CHECK(valid());
  CHECK_EQ(image.type(), CV_32FC1);
  const int r = options_.radius_px, n = 2 * r + 1;
  AffineWarp w = warp_;
  w.translation = initial_center_px;
  double bias = 0.0, step = 0.0;
  std::vector<float> sampled(n * n);
  last_failure_ = AlignFailure::kOutsideImage;
  bool converged = false;
  for (int it = 0; it < options_.max_iterations; ++it) {
    Eigen::Matrix<double, 7, 1> b = Eigen::Matrix<double, 7, 1>::Zero();
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector2d p = w.linear * Eigen::Vector2d(i - r, j - r) + w.translation;
        const int k = j * n + i;
        if (!SampleBilinear(image, p.x(), p.y(), &sampled[k])) return false;
        const double e = sampled[k] - template_[k] - bias;
        b += sd_[k].cast<double>() * e;
      }
    }
    const Eigen::Matrix<double, 7, 1> d = hessian_inverse_ * b;
    Eigen::Matrix3d delta;
    delta << 1.0 + d(0), d(2), d(4), d(1), 1.0 + d(3), d(5), 0.0, 0.0, 1.0;
    Eigen::Matrix3d cur = Eigen::Matrix3d::Identity();
    cur.topLeftCorner<2, 2>() = w.linear;
    cur.topRightCorner<2, 1>() = w.translation;
    cur = cur * delta.inverse();  // W(x; p) <- W(x; p) o W(x; Δp)^-1
    w.linear = cur.topLeftCorner<2, 2>();
    w.translation = cur.topRightCorner<2, 1>();
    bias += d(6);
    step = 0.0;  // the update's largest move of a template corner
    for (const Eigen::Vector2d& c : {Eigen::Vector2d(-r, -r), Eigen::Vector2d(r, -r),
                                     Eigen::Vector2d(-r, r), Eigen::Vector2d(r, r)}) {
      step = std::max(step, ((delta.topLeftCorner<2, 2>() - Eigen::Matrix2d::Identity()) * c +
                             delta.topRightCorner<2, 1>())
                                .norm());
    }
    if (!std::isfinite(step)) {
      last_failure_ = AlignFailure::kNotConverged;
      return false;
    }
    if (step < options_.epsilon_px) {
      converged = true;
      break;
    }
  }
  if (!converged && !(step < 10.0 * options_.epsilon_px)) {
    last_failure_ = AlignFailure::kNotConverged;
    return false;
  }
  // Zero-mean normalised cross-correlation at the final warp.
  double mean = 0.0;
  for (int k = 0; k < n * n; ++k) {
    const Eigen::Vector2d p = w.linear * Eigen::Vector2d(k % n - r, k / n - r) + w.translation;
    if (!SampleBilinear(image, p.x(), p.y(), &sampled[k])) return false;
    mean += sampled[k];
  }
  mean /= n * n;
  double dot = 0.0, norm2 = 0.0;
  for (int k = 0; k < n * n; ++k) {
    dot += template_[k] * (sampled[k] - mean);
    norm2 += (sampled[k] - mean) * (sampled[k] - mean);
  }
  last_ncc_ = norm2 > 0.0 ? dot / (template_norm_ * std::sqrt(norm2)) : 0.0;
  if (!(last_ncc_ >= options_.min_ncc)) {
    last_failure_ = AlignFailure::kLowCorrelation;
    return false;
  }
  last_failure_ = AlignFailure::kNone;
  warp_ = w;
  return true;
}

bool AffinePatch::NeedsNewTemplate() const {
  const Eigen::Vector2d s = Eigen::JacobiSVD<Eigen::Matrix2d>(warp_.linear).singularValues();
  return s(0) > options_.max_scale || s(1) < 1.0 / options_.max_scale;
}

}  // namespace roughlabel::calibration
