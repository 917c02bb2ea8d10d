// roughlabel roughness --input F --output G [--radius 0.2 --mode abs|max|mean --threads N
// --include_query]: point-to-plane roughness of a cloud file (SPEC §9, §7).
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "flags.h"
#include "roughlabel/pipeline/roughness_file.h"

DEFINE_string(input, "", "roughness: input cloud (.xyz/.asc/.txt columns x y z, .pcd, .ply).");
DEFINE_string(output, "",
              "roughness: output .asc/.xyz/.txt (lines 'x y z value', nan = none) or .pcd.");
DEFINE_double(radius, 0.2, "roughness: kernel radius in metres (thesis eq. 3.6).");
DEFINE_string(mode, "abs", "roughness: abs (eq. 3.9) | max (eq. 3.10) | mean (eq. 3.11).");
DEFINE_bool(include_query, false,
            "roughness: count the query point in its own neighbourhood (thesis eq. 3.6 literally; "
            "default excludes it, like CloudCompare).");

namespace roughlabel::apps {

int RunRoughness(const Args& args) {
  const std::string cmd = "roughness";
  if (!args.empty()) return Fail(cmd, "unexpected argument '" + args[0] + "' (use --input F)");
  pipeline::RoughnessFileOptions options;
  options.input_path = FLAGS_input;
  options.output_path = FLAGS_output;
  options.roughness.radius_m = FLAGS_radius;
  options.roughness.include_query = FLAGS_include_query;
  options.roughness.num_threads = FLAGS_threads;
  const StatusOr<pointcloud::P2PMode> mode = pointcloud::ParseP2PMode(FLAGS_mode);
  if (!mode.ok()) return Fail(cmd, mode.status().message() + " (--mode)");
  options.roughness.mode = *mode;
  const StatusOr<pipeline::RoughnessFileSummary> summary = pipeline::ComputeRoughnessFile(options);
  if (!summary.ok()) return Fail(cmd, summary.status().message());
  std::printf("roughness: %zu points, %zu with a value, mean %.6f m, max %.6f m, %.3f s -> %s\n",
              summary->points, summary->with_value, summary->mean_m, summary->max_m,
              summary->compute_s, options.output_path.c_str());
  return 0;
}

}  // namespace roughlabel::apps
