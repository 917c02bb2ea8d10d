#include "roughlabel/evaluation/terrain_separation.h"

#include <cmath>
#include <map>

namespace roughlabel::evaluation {

std::optional<double> TerrainEta2(const std::vector<TerrainSample>& samples) {
  // Per terrain: count, sum, sum of squares of y = log10 m (long double: 1e5 samples of
  // values near each other would lose the within-terrain sums in double).
  struct Sums {
    long double n = 0, s = 0, ss = 0;
  };
  std::map<std::string, Sums> groups;
  Sums all;
  for (const TerrainSample& sample : samples) {
    if (!(sample.metric > 0.0) || !std::isfinite(sample.metric)) continue;
    const long double y = std::log10(static_cast<long double>(sample.metric));
    for (Sums* g : {&groups[sample.terrain], &all}) {
      g->n += 1;
      g->s += y;
      g->ss += y * y;
    }
  }
  if (all.n < 2 || groups.size() < 2) return std::nullopt;
  const long double total = all.ss - all.s * all.s / all.n;
  if (!(total > 0)) return std::nullopt;
  long double within = 0;
  for (const auto& [terrain, g] : groups) within += g.ss - g.s * g.s / g.n;
  return static_cast<double>(1.0L - within / total);
}

}  // namespace roughlabel::evaluation
