#include "float_tiff_raw.h"

#include <tiffio.h>

#include <algorithm>
#include <cstring>
#include <vector>

namespace roughlabel::io::internal {
namespace {

// An in-memory file for TIFFClientOpen.
struct MemFile {
  std::string* data;
  toff_t pos = 0;
};

tsize_t Read(thandle_t h, tdata_t buf, tsize_t n) {
  auto* f = static_cast<MemFile*>(h);
  const toff_t avail = f->pos < f->data->size() ? f->data->size() - f->pos : 0;
  const tsize_t k = static_cast<tsize_t>(std::min<toff_t>(avail, static_cast<toff_t>(n)));
  std::memcpy(buf, f->data->data() + f->pos, static_cast<size_t>(k));
  f->pos += static_cast<toff_t>(k);
  return k;
}
tsize_t Write(thandle_t h, tdata_t buf, tsize_t n) {
  auto* f = static_cast<MemFile*>(h);
  const size_t end = static_cast<size_t>(f->pos) + static_cast<size_t>(n);
  if (end > f->data->size()) f->data->resize(end, '\0');
  std::memcpy(&(*f->data)[f->pos], buf, static_cast<size_t>(n));
  f->pos = end;
  return n;
}
toff_t Seek(thandle_t h, toff_t off, int whence) {
  auto* f = static_cast<MemFile*>(h);
  if (whence == SEEK_SET) f->pos = off;
  if (whence == SEEK_CUR) f->pos += off;
  if (whence == SEEK_END) f->pos = f->data->size() + off;
  return f->pos;
}
int Close(thandle_t) { return 0; }
toff_t Size(thandle_t h) { return static_cast<MemFile*>(h)->data->size(); }
int Map(thandle_t, tdata_t*, toff_t*) { return 0; }
void Unmap(thandle_t, tdata_t, toff_t) {}

}  // namespace

std::string EncodeFloatTiffRaw(const float* data, int width, int height, int level,
                               std::string* out) {
  out->clear();
  MemFile file{out};
  TIFFSetWarningHandler(nullptr);
  TIFF* tif = TIFFClientOpen("memory", "w", &file, Read, Write, Seek, Close, Size, Map, Unmap);
  if (!tif) return "cannot open an in-memory TIFF";
  const int rows_per_strip = 64;
  bool ok = TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, width) &&
            TIFFSetField(tif, TIFFTAG_IMAGELENGTH, height) &&
            TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 32) &&
            TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_IEEEFP) &&
            TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1) &&
            TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK) &&
            TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG) &&
            TIFFSetField(tif, TIFFTAG_COMPRESSION, COMPRESSION_ADOBE_DEFLATE) &&
            TIFFSetField(tif, TIFFTAG_ZIPQUALITY, level) &&
            TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, rows_per_strip);
  for (int row = 0; ok && row < height; row += rows_per_strip) {
    const int n = std::min(rows_per_strip, height - row);
    const tsize_t bytes = static_cast<tsize_t>(n) * width * 4;
    ok = TIFFWriteEncodedStrip(tif, static_cast<uint32_t>(row / rows_per_strip),
                               const_cast<float*>(data + static_cast<size_t>(row) * width),
                               bytes) == bytes;
  }
  TIFFClose(tif);
  return ok ? "" : "libtiff refused the image";
}

}  // namespace roughlabel::io::internal
