// Test helper: a smooth random grey texture (KLT-trackable), the same bytes for a seed.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

namespace roughlabel::calibration::testing {

inline cv::Mat RandomGreyTexture(int w, int h, uint64_t seed) {
  cv::Mat small(h / 8, w / 8, CV_8UC1);
  std::mt19937_64 gen(seed);
  for (int v = 0; v < small.rows; ++v)
    for (int u = 0; u < small.cols; ++u) small.at<uchar>(v, u) = static_cast<uchar>(gen() % 256);
  cv::Mat big;
  cv::resize(small, big, cv::Size(w, h), 0, 0, cv::INTER_CUBIC);
  cv::GaussianBlur(big, big, cv::Size(5, 5), 1.5);
  return big;
}

}  // namespace roughlabel::calibration::testing
