#include "roughlabel/core/options_check.h"

#include <algorithm>
#include <thread>

namespace roughlabel {

int ResolveThreads(int requested) {
  if (requested > 0) return std::min(requested, kMaxThreads);
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(cores, 1, kMaxThreads);
}

}  // namespace roughlabel
