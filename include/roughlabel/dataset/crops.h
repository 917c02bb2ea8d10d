// Image and label geometry for training sets (thesis §5.3, §5.4; SPEC §12): the sub-image in
// front of the robot, nearest-neighbour resizing, and 64x64 patch sampling. Pure.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "roughlabel/core/status.h"

namespace roughlabel::dataset {

// A width x height window touching the bottom edge of the image and centred horizontally:
// rows [H - height, H), columns [(W - width) / 2, (W - width) / 2 + width) (integer division).
// This is our reading of the thesis's "300x726 area directly in front of the robot" (fig.
// 5.13): the label rows are the bottom 300 (SPEC §6, --max_label_rows) and the first labeled
// row is 725 px wide around the image centre. Error if the image is smaller than the window.
StatusOr<cv::Rect> BottomCentredWindow(cv::Size image, int width, int height);

// Nearest-neighbour resize that samples pixel centres: destination (x, y) takes source
// (floor((x + 0.5) * W / w), floor((y + 0.5) * H / h)). Works for any type and channel count,
// so labels keep their exact class values.
cv::Mat ResizeNearest(const cv::Mat& src, cv::Size size);

struct PatchOptions {
  int patch_size_px = 64;
  // Region of patch centres: region_width_px wide, centred horizontally, region_height_px
  // tall, ending bottom_margin_px above the bottom row (the thesis's 268x724 region above
  // the bottom 32 rows, fig. 5.5), so that no patch leaves the image.
  int region_width_px = 724;
  int region_height_px = 268;
  int bottom_margin_px = 32;
  int stride_px = 32;  // grid spacing of the centres, starting at the region's top-left
  double min_labeled_fraction = 0.6;
  int num_classes = 4;
  int ignore_value = 4;

  // Sizes and stride >= 1, margin >= 0, min_labeled_fraction in [0, 1], num_classes in
  // 1..65535, ignore_value >= 0.
  Status Check() const;
};

struct Patch {
  cv::Rect rect;     // [x - size/2, x + size/2) x [y - size/2, y + size/2)
  int centre_x = 0;  // full-image pixel coordinates of the centre pixel
  int centre_y = 0;
  int64_t labeled_pixels = 0;
  double labeled_fraction = 0.0;
  double mean_label = 0.0;  // mean class value of the labeled pixels (thesis §5.3)
};

// Patches on a grid of centres in the region whose labeled share is at least
// min_labeled_fraction. A labeled pixel is a value in [0, num_classes) other than the ignore
// value. Errors: region or patches not inside the image, bad label image.
StatusOr<std::vector<Patch>> SamplePatches(const cv::Mat& labels, const PatchOptions& options);

}  // namespace roughlabel::dataset
