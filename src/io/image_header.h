// Internal to io: the width x height an encoded PNG, JPEG or TIFF declares, read from its header
// without decoding it, so a "decompression bomb" (a 270 KB PNG that declares 16000 x 16000)
// is refused before OpenCV allocates its pixels.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "roughlabel/core/status.h"

namespace roughlabel::io::internal {

// The largest image (width x height) a file or CompressedImage may declare: 100 megapixels
// (docs/decisions.md, "Reliability: io readers").
inline constexpr int64_t kMaxImagePixels = 100'000'000;
// The longest side any image (file, message, CameraInfo, rig camera) may have, in pixels.
inline constexpr uint32_t kMaxImageSide = 100'000;

struct DeclaredImageSize {
  std::string format;  // "png", "jpeg" or "tiff"
  int64_t width = 0;
  int64_t height = 0;
};

// Reads the size from a PNG IHDR, a JPEG SOFn or a TIFF's first IFD; an error naming `where`
// for anything else or a header that is cut short.
StatusOr<DeclaredImageSize> ReadDeclaredImageSize(const uint8_t* data, size_t size,
                                                  const std::string& where);

// ReadDeclaredImageSize, then an error unless 1 <= width, height and width x height <=
// `max_pixels`. `formats` lists the accepted formats ("png,jpeg" or "png,jpeg,tiff").
Status CheckEncodedImage(const uint8_t* data, size_t size, const std::string& formats,
                         const std::string& where, int64_t max_pixels = kMaxImagePixels);

}  // namespace roughlabel::io::internal
