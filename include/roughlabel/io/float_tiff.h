// Deflate-compressed float32 TIFF encoding of a single-channel image, in memory
// (WriteImageAtomic uses it for every CV_32FC1 .tif/.tiff). OpenCV 4.6 writes CV_32F TIFFs
// uncompressed (2.2 MB for 1024x544) whatever IMWRITE_TIFF_COMPRESSION says; label value and
// velocity images are mostly NaN / 0, so deflate shrinks them ~150x at about the cost of the copy.
// The files read back bit-exactly with cv::imread(IMREAD_UNCHANGED) as CV_32FC1.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "roughlabel/core/status.h"

namespace roughlabel::io {

// `image` must be CV_32FC1. `level` is the zlib level (1 = fastest). Deterministic bytes.
StatusOr<std::string> EncodeFloatTiff(const cv::Mat& image, int level = 1);

}  // namespace roughlabel::io
