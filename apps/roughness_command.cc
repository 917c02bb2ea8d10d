// roughlabel roughness --input F --output G [--radius 0.2 --mode abs|max|mean --threads N
// --include_query]: point-to-plane roughness of a cloud file (SPEC §9, §7). Every default is
// RoughnessFileOptions' (option_flags.h).
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "flags.h"
#include "option_flags.h"
#include "roughlabel/pipeline/roughness_file.h"

namespace {
const roughlabel::pipeline::RoughnessFileOptions kDefaults;
}  // namespace

// (gflags type, flag, RoughnessFileOptions field, help)
#define ROUGHNESS_FLAGS(X)                                                                      \
  X(string, input, input_path,                                                                  \
    "roughness: input cloud (.xyz/.asc/.txt columns x y z, .pcd, .ply).")                       \
  X(string, output, output_path,                                                                \
    "roughness: output .asc/.xyz/.txt (lines 'x y z value', nan = none) or .pcd.")              \
  X(double, radius, roughness.radius_m, "roughness: kernel radius in metres (thesis eq. 3.6).") \
  X(bool, include_query, roughness.include_query,                                               \
    "roughness: count the query point in its own neighbourhood (thesis eq. 3.6 literally; "     \
    "default excludes it, like CloudCompare).")

ROUGHNESS_FLAGS(ROUGHLABEL_DEFINE_FLAG)
DEFINE_string(mode, roughlabel::pointcloud::P2PModeName(kDefaults.roughness.mode).c_str(),
              "roughness: abs (eq. 3.9) | max (eq. 3.10) | mean (eq. 3.11).");

namespace roughlabel::apps {

int RunRoughness(const Args& args) {
  const std::string cmd = "roughness";
  if (!args.empty()) return Fail(cmd, "unexpected argument '" + args[0] + "' (use --input F)");
  static const FieldFlags fields = {
      ROUGHNESS_FLAGS(ROUGHLABEL_FIELD_FLAG){"roughness.mode", "mode"},
      {"roughness.num_threads", "threads"}};
  pipeline::RoughnessFileOptions options;
  ROUGHNESS_FLAGS(ROUGHLABEL_SET_FIELD)
  options.roughness.num_threads = ThreadsFlag(options.roughness.num_threads);
  const StatusOr<pointcloud::P2PMode> mode = pointcloud::ParseP2PMode(FLAGS_mode);
  if (!mode.ok()) return Fail(cmd, mode.status().message() + " (--mode)");
  options.roughness.mode = *mode;
  const StatusOr<pipeline::RoughnessFileSummary> summary = pipeline::ComputeRoughnessFile(options);
  if (!summary.ok()) return Fail(cmd, WithFlagNames(summary.status().message(), fields));
  std::printf("roughness: %zu points, %zu with a value, mean %.6f m, max %.6f m, %.3f s -> %s\n",
              summary->points, summary->with_value, summary->mean_m, summary->max_m,
              summary->compute_s, options.output_path.c_str());
  return 0;
}

}  // namespace roughlabel::apps
