#include "roughlabel/io/fingerprint.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <vector>

namespace roughlabel::io {

StatusOr<FileFingerprint> FingerprintFile(const std::string& path) {
  std::error_code ec;
  FileFingerprint f;
  f.size_bytes = std::filesystem::file_size(path, ec);
  if (ec) return Status::Error("cannot read the size of " + path + ": " + ec.message());
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error("cannot open " + path + ": " + std::strerror(errno));
  constexpr uint64_t kPiece = 1 << 20;
  uint64_t hash = 1469598103934665603ULL;
  auto mix = [&hash](uint8_t b) {
    hash ^= b;
    hash *= 1099511628211ULL;
  };
  std::vector<char> buffer(kPiece);
  const uint64_t size = f.size_bytes;
  const uint64_t middle = size > kPiece ? size / 2 - kPiece / 2 : 0;
  const uint64_t last = size > kPiece ? size - kPiece : 0;
  for (const uint64_t begin : {uint64_t{0}, middle, last}) {
    in.clear();
    in.seekg(static_cast<std::streamoff>(begin));
    in.read(buffer.data(), static_cast<std::streamsize>(std::min(kPiece, size - begin)));
    const std::streamsize n = in.gcount();
    for (std::streamsize i = 0; i < n; ++i) mix(static_cast<uint8_t>(buffer[i]));
  }
  for (int i = 0; i < 8; ++i) mix(static_cast<uint8_t>(size >> (8 * i)));
  std::ostringstream hex;
  hex << std::hex << std::setw(16) << std::setfill('0') << hash;
  f.sampled_fnv1a64 = hex.str();
  return f;
}

}  // namespace roughlabel::io
