#include "roughlabel/dataset/speed_brackets.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "roughlabel/core/options_check.h"

namespace roughlabel::dataset {

namespace {
int NumBrackets(const SpeedBracketOptions& o) {
  CHECK_GT(o.width_kmh, 0.0);
  CHECK_GT(o.max_kmh, 0.0);
  return std::max(1, static_cast<int>(std::ceil(o.max_kmh / o.width_kmh - 1e-9)));
}
}  // namespace

std::vector<SpeedBracket> MakeSpeedBrackets(const SpeedBracketOptions& options) {
  std::vector<SpeedBracket> brackets;
  const int n = NumBrackets(options);
  for (int k = 0; k < n; ++k) {
    SpeedBracket b;
    b.low_kmh = k * options.width_kmh;
    b.high_kmh = std::min(options.max_kmh, (k + 1) * options.width_kmh);
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%02g-%02gkmh", b.low_kmh, b.high_kmh);
    b.name = buf;
    brackets.push_back(b);
  }
  return brackets;
}

int SpeedBracketIndex(double speed_mps, const SpeedBracketOptions& options) {
  if (!std::isfinite(speed_mps)) return -1;
  const double kmh = std::abs(speed_mps) * 3.6;
  const int n = NumBrackets(options);
  // A tiny tolerance so that 10 km/h given as 2.7777… m/s lands in 10–20, not 0–10.
  const int k = static_cast<int>(std::floor(kmh / options.width_kmh + 1e-9));
  return std::min(k, n - 1);
}

Status SpeedBracketOptions::Check() const {
  // At most 1000 km/h and 1000 brackets (one folder each): beyond, a typo drives the loops.
  ROUGHLABEL_CHECK_FIELD(Positive(width_kmh) && width_kmh <= 1000.0, "width_kmh",
                         "in (0, 1000] km/h", width_kmh);
  ROUGHLABEL_CHECK_FIELD(Positive(max_kmh) && max_kmh <= 1000.0, "max_kmh", "in (0, 1000] km/h",
                         max_kmh);
  ROUGHLABEL_CHECK_FIELD(max_kmh / width_kmh <= 1000.0, "width_kmh",
                         "at least max_kmh / 1000 (at most 1000 brackets)", width_kmh);
  return Status::Ok();
}

}  // namespace roughlabel::dataset
