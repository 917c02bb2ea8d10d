// Wall time for people and benchmarks (progress lines, summaries; never in outputs that are
// compared byte for byte).
#pragma once

#include <chrono>

namespace roughlabel {

// Seconds of std::chrono::steady_clock from `t0` to now.
inline double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace roughlabel
