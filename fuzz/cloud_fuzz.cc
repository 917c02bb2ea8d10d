// Fuzzes the point cloud readers (io/cloud_io.h): the first byte picks .xyz, .pcd or .ply,
// the rest is the file. PCL reads files only, so PCD/PLY bytes go through a temporary file
// and ReadPointCloud, the same path `roughlabel roughness` takes.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "roughlabel/io/cloud_io.h"

namespace {

std::string TempPath(const char* ext) {
  // /dev/shm when there is one: a RAM file system keeps the executions fast.
  static const std::string dir = [] {
    std::error_code ec;
    std::filesystem::path base =
        std::filesystem::is_directory("/dev/shm", ec) ? "/dev/shm" : "/tmp";
    base /= "roughlabel_cloud_fuzz_" + std::to_string(getpid());
    std::filesystem::create_directories(base, ec);
    return base.string();
  }();
  return dir + "/input" + ext;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  const int kind = data[0] % 3;
  if (kind == 0) {
    (void)roughlabel::io::ParseXyzText(bytes, "fuzz.xyz");
    return 0;
  }
  const std::string path = TempPath(kind == 1 ? ".pcd" : ".ply");
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
  } else {
    __builtin_trap();  // the fuzzer's own environment is broken
  }
  (void)roughlabel::io::ReadPointCloud(path);
  return 0;
}
