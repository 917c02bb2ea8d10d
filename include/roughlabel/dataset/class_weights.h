// Median-frequency class balancing (thesis eq. 5.3, after Eigen & Fergus; SegNet's
// `class_weighting`). Pure: label images in, weights out.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "roughlabel/core/status.h"

namespace roughlabel::dataset {

// Running counts over a set of label images.
struct ClassFrequencies {
  explicit ClassFrequencies(int num_classes = 4)
      : num_classes(num_classes),
        class_pixels(num_classes, 0),
        image_pixels(num_classes, 0),
        images(num_classes, 0) {}
  int num_classes;
  std::vector<int64_t> class_pixels;  // pixels of class c over all images
  std::vector<int64_t> image_pixels;  // Σ (width x height) over the images where c occurs
  std::vector<int64_t> images;        // number of images where c occurs
  int64_t total_images = 0;
};

// Adds one label image (single channel, 8/16 bit). Pixels equal to `ignore_value` or to the
// no-information value num_classes count for no class (but are part of the image size, as in
// eq. 5.3). Any other value outside [0, num_classes) is an error naming the pixel.
Status AddLabelImage(const cv::Mat& labels, int ignore_value, ClassFrequencies* frequencies);

struct ClassWeights {
  // freq(c) = class_pixels / image_pixels (eq. 5.3); 0 where the class never occurs.
  std::vector<double> frequency;
  std::vector<bool> present;
  // Median of freq(c) over the present classes (mean of the two middle values when their
  // number is even, like numpy.median, which SegNet's scripts used).
  double median_frequency = 0.0;
  // alpha_c = median_freq / freq(c); 0 for a class that never occurs (no pixel to weight).
  std::vector<double> weight;
};

ClassWeights MedianFrequencyWeights(const ClassFrequencies& frequencies);

// The weights as a Caffe/SegNet `loss_param` block (one `class_weighting:` per class, with
// `ignore_label`), ready to paste into a prototxt.
std::string CaffeLossParam(const ClassWeights& weights, int ignore_label);

}  // namespace roughlabel::dataset
