// Internal to io: the sizes a PCD or PLY header claims, checked against the bytes that follow
// it before PCL reads the file (PCL allocates what the header claims: a 200-byte file that
// claims 4 billion points would make it allocate gigabytes).
#pragma once

#include <string>

#include "roughlabel/core/status.h"

namespace roughlabel::io::internal {

// `bytes` is the whole file. An error naming `path` when the header is cut short, malformed,
// or claims more points (x bytes per point) than the data after it can hold. For PCD
// binary_compressed data the compressed and uncompressed sizes are checked too.
Status CheckPcdHeader(const std::string& bytes, const std::string& path);
Status CheckPlyHeader(const std::string& bytes, const std::string& path);

}  // namespace roughlabel::io::internal
