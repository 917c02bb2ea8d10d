// libtiff side of EncodeFloatTiff, kept apart from OpenCV headers (libtiff's deprecated
// int64 typedefs clash with OpenCV's in one translation unit).
#pragma once

#include <string>

namespace roughlabel::io::internal {

// Encodes width x height floats (row-major) as a deflate TIFF into *out. Returns "" on
// success, else the error.
std::string EncodeFloatTiffRaw(const float* data, int width, int height, int level,
                               std::string* out);

}  // namespace roughlabel::io::internal
