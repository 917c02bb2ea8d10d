#include "roughlabel/io/float_tiff.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include "float_tiff_raw.h"

namespace roughlabel::io {

StatusOr<std::string> EncodeFloatTiff(const cv::Mat& image, int level) {
  if (image.empty() || image.type() != CV_32FC1) {
    return Status::Error("EncodeFloatTiff needs a non-empty CV_32FC1 image");
  }
  cv::Mat contiguous = image.isContinuous() ? image : image.clone();
  std::string out;
  const std::string error = internal::EncodeFloatTiffRaw(contiguous.ptr<float>(0), contiguous.cols,
                                                         contiguous.rows, level, &out);
  if (!error.empty()) return Status::Error("TIFF encoding failed: " + error);
  return out;
}

}  // namespace roughlabel::io
