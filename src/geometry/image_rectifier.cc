#include "roughlabel/geometry/image_rectifier.h"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace roughlabel::geometry {

StatusOr<ImageRectifier> ImageRectifier::Create(const Eigen::Matrix3d& raw_K,
                                                const LensDistortion& lens, int raw_width,
                                                int raw_height, const PinholeCamera& rectified) {
  ROUGHLABEL_RETURN_IF_ERROR(lens.Check());
  if (!(raw_K(0, 0) > 0.0) || !(raw_K(1, 1) > 0.0) || raw_width <= 0 || raw_height <= 0) {
    return Status::Error("the distorted camera needs K with fx, fy > 0 and a size (got fx " +
                         std::to_string(raw_K(0, 0)) + ", fy " + std::to_string(raw_K(1, 1)) +
                         ", " + std::to_string(raw_width) + "x" + std::to_string(raw_height) + ")");
  }
  if (!rectified.valid()) return Status::Error("the rectified camera is not valid");
  ImageRectifier r;
  r.raw_K_ = raw_K;
  r.lens_ = lens;
  r.raw_width_ = raw_width;
  r.raw_height_ = raw_height;
  r.rectified_ = rectified;
  r.map_x_.create(rectified.height, rectified.width, CV_32FC1);
  r.map_y_.create(rectified.height, rectified.width, CV_32FC1);
  int64_t inside = 0;
  for (int v = 0; v < rectified.height; ++v) {
    float* mx = r.map_x_.ptr<float>(v);
    float* my = r.map_y_.ptr<float>(v);
    for (int u = 0; u < rectified.width; ++u) {
      const Eigen::Vector2d raw = r.RawPixel(u, v);
      mx[u] = static_cast<float>(raw.x());
      my[u] = static_cast<float>(raw.y());
      if (raw.x() >= -0.5 && raw.x() < raw_width - 0.5 && raw.y() >= -0.5 &&
          raw.y() < raw_height - 0.5) {
        ++inside;
      }
    }
  }
  r.covered_fraction_ = static_cast<double>(inside) / (double(rectified.width) * rectified.height);
  cv::convertMaps(r.map_x_, r.map_y_, r.fixed_xy_, r.fixed_frac_, CV_16SC2, false);
  return r;
}

Eigen::Vector2d ImageRectifier::RawPixel(double u, double v) const {
  const Eigen::Vector2d x((u - rectified_.cx) / rectified_.fx, (v - rectified_.cy) / rectified_.fy);
  const Eigen::Vector2d d = Distort(lens_, x);
  return {raw_K_(0, 0) * d.x() + raw_K_(0, 1) * d.y() + raw_K_(0, 2),
          raw_K_(1, 1) * d.y() + raw_K_(1, 2)};
}

cv::Mat ImageRectifier::RectifyImage(const cv::Mat& raw) const {
  if (raw.cols != raw_width_ || raw.rows != raw_height_) return raw;
  cv::Mat out;
  cv::remap(raw, out, fixed_xy_, fixed_frac_, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar::all(0));
  return out;
}

cv::Mat ImageRectifier::RectifyDepth(const cv::Mat& raw_depth) const {
  if (raw_depth.cols != raw_width_ || raw_depth.rows != raw_height_) return raw_depth;
  cv::Mat out;
  cv::remap(raw_depth, out, map_x_, map_y_, cv::INTER_NEAREST, cv::BORDER_CONSTANT,
            cv::Scalar::all(std::numeric_limits<double>::quiet_NaN()));
  return out;
}

}  // namespace roughlabel::geometry
