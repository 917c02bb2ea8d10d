#include "roughlabel/dataset/crops.h"

#include <cstring>
#include <sstream>

#include "roughlabel/core/options_check.h"

namespace roughlabel::dataset {

StatusOr<cv::Rect> BottomCentredWindow(cv::Size image, int width, int height) {
  if (width <= 0 || height <= 0 || width > image.width || height > image.height) {
    std::ostringstream s;
    s << "a " << width << "x" << height << " window does not fit a " << image.width << "x"
      << image.height << " image; pass a smaller --subimage_width / --subimage_height";
    return Status::Error(s.str());
  }
  return cv::Rect((image.width - width) / 2, image.height - height, width, height);
}

cv::Mat ResizeNearest(const cv::Mat& src, cv::Size size) {
  CHECK(!src.empty());
  CHECK(size.width > 0 && size.height > 0);
  cv::Mat dst(size, src.type());
  const size_t elem = src.elemSize();
  std::vector<int> sx(size.width);
  for (int x = 0; x < size.width; ++x) {
    sx[x] = static_cast<int>((2 * static_cast<int64_t>(x) + 1) * src.cols / (2 * size.width));
  }
  for (int y = 0; y < size.height; ++y) {
    const int sy = static_cast<int>((2 * static_cast<int64_t>(y) + 1) * src.rows /
                                    (2 * static_cast<int64_t>(size.height)));
    const uint8_t* in = src.ptr<uint8_t>(sy);
    uint8_t* out = dst.ptr<uint8_t>(y);
    for (int x = 0; x < size.width; ++x) std::memcpy(out + x * elem, in + sx[x] * elem, elem);
  }
  return dst;
}

StatusOr<std::vector<Patch>> SamplePatches(const cv::Mat& labels, const PatchOptions& o) {
  if (labels.empty() || labels.channels() != 1 ||
      (labels.depth() != CV_8U && labels.depth() != CV_16U)) {
    return Status::Error("expected a non-empty single-channel 8- or 16-bit label image");
  }
  CHECK_GT(o.patch_size_px, 0);
  CHECK_GT(o.stride_px, 0);
  const int half = o.patch_size_px / 2;
  const int x0 = (labels.cols - o.region_width_px) / 2;
  const int y1 = labels.rows - o.bottom_margin_px;  // exclusive
  const int y0 = y1 - o.region_height_px;
  // Every centre in the region must give a patch inside the image.
  if (x0 - half < 0 || x0 + o.region_width_px - 1 - half + o.patch_size_px > labels.cols ||
      y0 - half < 0 || y1 - 1 - half + o.patch_size_px > labels.rows) {
    std::ostringstream s;
    s << "the " << o.region_width_px << "x" << o.region_height_px << " patch region "
      << o.bottom_margin_px << " px above the bottom, with " << o.patch_size_px
      << " px patches, does not fit a " << labels.cols << "x" << labels.rows
      << " image; adjust --patch_region_width / --patch_region_height";
    return Status::Error(s.str());
  }
  // Integral counts of labeled pixels and of their class sum.
  cv::Mat labeled(labels.size(), CV_32SC1), value(labels.size(), CV_32SC1);
  for (int r = 0; r < labels.rows; ++r) {
    for (int c = 0; c < labels.cols; ++c) {
      const int v = labels.depth() == CV_8U ? labels.at<uint8_t>(r, c) : labels.at<uint16_t>(r, c);
      const bool is_labeled = v != o.ignore_value && v < o.num_classes;
      if (!is_labeled && v != o.ignore_value && v != o.num_classes) {
        std::ostringstream s;
        s << "label value " << v << " at pixel (x=" << c << ", y=" << r
          << ") is outside the class range 0.." << o.num_classes - 1;
        return Status::Error(s.str());
      }
      labeled.at<int>(r, c) = is_labeled ? 1 : 0;
      value.at<int>(r, c) = is_labeled ? v : 0;
    }
  }
  cv::Mat labeled_sum(labels.rows + 1, labels.cols + 1, CV_64FC1, cv::Scalar(0));
  cv::Mat value_sum(labels.rows + 1, labels.cols + 1, CV_64FC1, cv::Scalar(0));
  for (int r = 0; r < labels.rows; ++r) {
    for (int c = 0; c < labels.cols; ++c) {
      labeled_sum.at<double>(r + 1, c + 1) =
          labeled.at<int>(r, c) + labeled_sum.at<double>(r, c + 1) +
          labeled_sum.at<double>(r + 1, c) - labeled_sum.at<double>(r, c);
      value_sum.at<double>(r + 1, c + 1) = value.at<int>(r, c) + value_sum.at<double>(r, c + 1) +
                                           value_sum.at<double>(r + 1, c) -
                                           value_sum.at<double>(r, c);
    }
  }
  auto box = [](const cv::Mat& s, const cv::Rect& rc) {
    return s.at<double>(rc.y + rc.height, rc.x + rc.width) - s.at<double>(rc.y, rc.x + rc.width) -
           s.at<double>(rc.y + rc.height, rc.x) + s.at<double>(rc.y, rc.x);
  };
  const double area = static_cast<double>(o.patch_size_px) * o.patch_size_px;
  std::vector<Patch> patches;
  for (int cy = y0; cy < y1; cy += o.stride_px) {
    for (int cx = x0; cx < x0 + o.region_width_px; cx += o.stride_px) {
      Patch p;
      p.rect = cv::Rect(cx - half, cy - half, o.patch_size_px, o.patch_size_px);
      p.centre_x = cx;
      p.centre_y = cy;
      p.labeled_pixels = static_cast<int64_t>(box(labeled_sum, p.rect));
      p.labeled_fraction = static_cast<double>(p.labeled_pixels) / area;
      if (p.labeled_pixels == 0 || p.labeled_fraction < o.min_labeled_fraction) continue;
      p.mean_label = box(value_sum, p.rect) / static_cast<double>(p.labeled_pixels);
      patches.push_back(p);
    }
  }
  return patches;
}

Status PatchOptions::Check() const {
  // Up to kMaxImageSidePx: larger than any camera image; beyond, sizes drive allocations.
  constexpr int kMax = kMaxImageSidePx;
  ROUGHLABEL_CHECK_FIELD(InRange(patch_size_px, 1, kMax), "patch_size_px", "in 1..8192 px",
                         patch_size_px);
  ROUGHLABEL_CHECK_FIELD(InRange(stride_px, 1, kMax), "stride_px", "in 1..8192 px", stride_px);
  ROUGHLABEL_CHECK_FIELD(InRange(region_width_px, 1, kMax), "region_width_px", "in 1..8192 px",
                         region_width_px);
  ROUGHLABEL_CHECK_FIELD(InRange(region_height_px, 1, kMax), "region_height_px", "in 1..8192 px",
                         region_height_px);
  ROUGHLABEL_CHECK_FIELD(InRange(bottom_margin_px, 0, kMax), "bottom_margin_px", "in 0..8192 px",
                         bottom_margin_px);
  ROUGHLABEL_CHECK_FIELD(InRange(min_labeled_fraction, 0.0, 1.0), "min_labeled_fraction",
                         "in [0, 1]", min_labeled_fraction);
  ROUGHLABEL_CHECK_FIELD(num_classes >= 1 && num_classes <= 65535, "num_classes", "in 1..65535",
                         num_classes);
  ROUGHLABEL_CHECK_FIELD(ignore_value >= 0, "ignore_value", ">= 0", ignore_value);
  return Status::Ok();
}

}  // namespace roughlabel::dataset
