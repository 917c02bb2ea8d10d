#include "image_header.h"

#include <algorithm>

namespace roughlabel::io::internal {
namespace {

uint32_t Be16(const uint8_t* p) { return (uint32_t{p[0]} << 8) | p[1]; }
uint32_t Be32(const uint8_t* p) { return (Be16(p) << 16) | Be16(p + 2); }
uint32_t Le16(const uint8_t* p) { return (uint32_t{p[1]} << 8) | p[0]; }
uint32_t Le32(const uint8_t* p) { return (Le16(p + 2) << 16) | Le16(p); }

StatusOr<DeclaredImageSize> PngSize(const uint8_t* d, size_t n, const std::string& where) {
  // 8-byte signature, then the IHDR chunk: length, "IHDR", width, height (big-endian).
  if (n < 24 || std::string(reinterpret_cast<const char*>(d + 12), 4) != "IHDR") {
    return Status::Error(where + ": PNG without an IHDR header (truncated or corrupt)");
  }
  return DeclaredImageSize{"png", Be32(d + 16), Be32(d + 20)};
}

StatusOr<DeclaredImageSize> JpegSize(const uint8_t* d, size_t n, const std::string& where) {
  size_t pos = 2;  // after SOI
  while (pos + 4 <= n) {
    if (d[pos] != 0xFF) {
      return Status::Error(where + ": JPEG marker expected at byte " + std::to_string(pos) +
                           " (corrupt)");
    }
    const uint8_t marker = d[pos + 1];
    if (marker == 0xFF) {  // fill byte
      ++pos;
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length
      pos += 2;
      continue;
    }
    const size_t length = Be16(d + pos + 2);
    const bool sof =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof) {
      if (length < 7 || pos + 2 + 7 > n) break;
      return DeclaredImageSize{"jpeg", Be16(d + pos + 7), Be16(d + pos + 5)};
    }
    if (marker == 0xDA || marker == 0xD9 || length < 2) break;  // scan or end before a frame
    pos += 2 + length;
  }
  return Status::Error(where + ": JPEG without a frame header (SOF) before its data (corrupt)");
}

StatusOr<DeclaredImageSize> TiffSize(const uint8_t* d, size_t n, const std::string& where) {
  const bool le = d[0] == 'I';
  auto u16 = [&](size_t at) { return le ? Le16(d + at) : Be16(d + at); };
  auto u32 = [&](size_t at) { return le ? Le32(d + at) : Be32(d + at); };
  const Status bad = Status::Error(where + ": TIFF whose first IFD is cut short (corrupt)");
  if (n < 8) return bad;
  const size_t ifd = u32(4);
  if (ifd > n || n - ifd < 2) return bad;
  const size_t entries = u16(ifd);
  if ((n - ifd - 2) / 12 < entries) return bad;
  DeclaredImageSize out{"tiff", 0, 0};
  for (size_t k = 0; k < entries; ++k) {
    const size_t e = ifd + 2 + 12 * k;
    const uint32_t tag = u16(e), type = u16(e + 2);
    if (tag != 256 && tag != 257) continue;                     // ImageWidth, ImageLength
    const int64_t value = type == 3 ? u16(e + 8) : u32(e + 8);  // SHORT or LONG
    (tag == 256 ? out.width : out.height) = value;
  }
  return out;
}

}  // namespace

StatusOr<DeclaredImageSize> ReadDeclaredImageSize(const uint8_t* data, size_t size,
                                                  const std::string& where) {
  static const uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (size >= 8 && std::equal(kPng, kPng + 8, data)) return PngSize(data, size, where);
  if (size >= 3 && data[0] == 0xFF && data[1] == 0xD8 && data[2] == 0xFF) {
    return JpegSize(data, size, where);
  }
  if (size >= 4 && ((data[0] == 'I' && data[1] == 'I' && data[2] == 42 && data[3] == 0) ||
                    (data[0] == 'M' && data[1] == 'M' && data[2] == 0 && data[3] == 42))) {
    return TiffSize(data, size, where);
  }
  return Status::Error(where + ": not a PNG, JPEG or TIFF image (unknown or missing signature)");
}

Status CheckEncodedImage(const uint8_t* data, size_t size, const std::string& formats,
                         const std::string& where, int64_t max_pixels) {
  ROUGHLABEL_ASSIGN_OR_RETURN(const DeclaredImageSize s, ReadDeclaredImageSize(data, size, where));
  if (("," + formats + ",").find("," + s.format + ",") == std::string::npos) {
    return Status::Error(where + ": " + s.format + " data where " + formats + " is expected");
  }
  const std::string dims = std::to_string(s.width) + "x" + std::to_string(s.height);
  if (s.width < 1 || s.height < 1) {
    return Status::Error(where + ": " + s.format + " header declares an empty image (" + dims +
                         ")");
  }
  // Each side is below 2^32, so the product is computed only once both are in range.
  if (s.width > max_pixels || s.height > max_pixels || s.width * s.height > max_pixels) {
    const std::string pixels = s.width > max_pixels || s.height > max_pixels
                                   ? std::string("too many")
                                   : std::to_string(s.width * s.height);
    return Status::Error(where + ": " + s.format + " header declares " + dims + " = " + pixels +
                         " pixels, more than the limit of " + std::to_string(max_pixels) +
                         " (a corrupt file or a decompression bomb); refusing to decode it");
  }
  return Status::Ok();
}

}  // namespace roughlabel::io::internal
