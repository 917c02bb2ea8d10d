// roughlabel demo [--out DIR] [--duration_s S] [--seed N]: simulate, calibrate, label, compare.
// Every default is DemoOptions' (option_flags.h).
#include <iostream>

#include "commands.h"
#include "flags.h"
#include "option_flags.h"
#include "roughlabel/pipeline/demo.h"

namespace {
const roughlabel::pipeline::DemoOptions kDefaults;
}  // namespace

// (gflags type, flag, DemoOptions field, help)
#define DEMO_FLAGS(X)                                                                     \
  X(double, demo_duration_s, duration_s, "demo: length of the simulated drive, seconds.") \
  X(bool, demo_p2p, p2p, "demo: point-to-plane labels too.")                              \
  X(bool, demo_quick, quick, "demo: quarter resolution, for tests.")                      \
  X(bool, demo_calibrate, calibrate, "demo: calibrate the rig from the bag and label with it.")

DEMO_FLAGS(ROUGHLABEL_DEFINE_FLAG)

namespace roughlabel::apps {

int RunDemo(const Args& args) {
  if (!args.empty()) return Fail("demo", "takes no positional arguments");
  static const FieldFlags fields = {DEMO_FLAGS(ROUGHLABEL_FIELD_FLAG){"out_dir", "out"},
                                    {"seed", "seed"},
                                    {"threads", "threads"}};
  pipeline::DemoOptions options;
  DEMO_FLAGS(ROUGHLABEL_SET_FIELD)
  if (!FLAGS_out.empty()) options.out_dir = FLAGS_out;
  if (FlagGiven("seed")) options.seed = static_cast<uint64_t>(FLAGS_seed);  // >= 0 (main)
  options.threads = ThreadsFlag(options.threads);
  options.overwrite = FLAGS_overwrite;
  const auto summary = pipeline::RunDemo(options);
  if (!summary.ok()) return Fail("demo", WithFlagNames(summary.status().message(), fields));
  std::cout << summary->report;
  return 0;
}

}  // namespace roughlabel::apps
