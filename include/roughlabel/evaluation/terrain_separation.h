// How well a roughness metric separates known terrain types (issue 17; the simulator knows the
// surface under the robot): eta^2 of log10 m by terrain, the fraction of the variance of the
// log metric that the terrain type explains,
//
//   eta^2 = 1 - sum_terrain sum_i (y_i - mean_terrain)^2 / sum_i (y_i - mean_all)^2,
//   y = log10 m,
//
// 1 = every terrain reads one value at every speed, 0 = the metric says nothing of the
// terrain. Speed that moves one terrain's metric adds to the within-terrain sum and lowers it.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace roughlabel::evaluation {

struct TerrainSample {
  std::string terrain;  // the surface under the robot (all of its footprint on one surface)
  double metric = 0.0;  // > 0 and finite, else the sample is not counted
};

// eta^2 as above over the samples with a positive finite metric; nullopt when fewer than two
// such samples, fewer than two terrains among them, or no variance at all.
std::optional<double> TerrainEta2(const std::vector<TerrainSample>& samples);

}  // namespace roughlabel::evaluation
