// `roughlabel roughness`: point-to-plane roughness of a cloud file (SPEC §9, §7).
#pragma once

#include <string>

#include "roughlabel/core/status.h"
#include "roughlabel/pointcloud/roughness.h"

namespace roughlabel::pipeline {

struct RoughnessFileOptions {
  std::string input_path;   // .xyz/.asc/.txt, .pcd, .ply
  std::string output_path;  // .asc/.xyz/.txt ("x y z value" lines) or .pcd
  pointcloud::RoughnessOptions roughness;

  // Both paths given; `roughness.` in range.
  Status Check() const;
};

struct RoughnessFileSummary {
  size_t points = 0;
  size_t with_value = 0;   // points with a roughness value (the others are written as nan)
  double compute_s = 0.0;  // wall time of the roughness computation alone
  double mean_m = 0.0;     // over the points with a value
  double max_m = 0.0;
};

// Reads the cloud, computes one value per point (input order) and writes it atomically.
StatusOr<RoughnessFileSummary> ComputeRoughnessFile(const RoughnessFileOptions& options);

}  // namespace roughlabel::pipeline
