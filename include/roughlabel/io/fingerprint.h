// A cheap fingerprint of a large file (a bag of hundreds of GB): its size and an FNV-1a 64 of
// its first, middle and last MiB. It tells two different bags apart without reading them;
// the same bytes moved or copied elsewhere keep their fingerprint.
#pragma once

#include <cstdint>
#include <string>

#include "roughlabel/core/status.h"

namespace roughlabel::io {

struct FileFingerprint {
  uint64_t size_bytes = 0;
  std::string sampled_fnv1a64;  // 16 hex digits
};

StatusOr<FileFingerprint> FingerprintFile(const std::string& path);

}  // namespace roughlabel::io
