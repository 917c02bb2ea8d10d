// roughlabel demo [--out DIR] [--duration_s S] [--seed N]: simulate, calibrate, label, compare.
#include <iostream>

#include "commands.h"
#include "flags.h"
#include "roughlabel/pipeline/demo.h"

DEFINE_double(demo_duration_s, 20.0, "demo: length of the simulated drive, seconds.");
DEFINE_bool(demo_p2p, true, "demo: point-to-plane labels too.");
DEFINE_bool(demo_quick, false, "demo: quarter resolution, for tests.");
DEFINE_bool(demo_calibrate, true, "demo: calibrate the rig from the bag and label with it.");

namespace roughlabel::apps {

int RunDemo(const Args& args) {
  if (!args.empty()) return Fail("demo", "takes no positional arguments");
  pipeline::DemoOptions options;
  if (!FLAGS_out.empty()) options.out_dir = FLAGS_out;
  options.duration_s = FLAGS_demo_duration_s;
  options.seed = static_cast<uint64_t>(FLAGS_seed);
  options.p2p = FLAGS_demo_p2p;
  options.calibrate = FLAGS_demo_calibrate;
  options.quick = FLAGS_demo_quick;
  options.threads = FLAGS_threads == 1 ? 2 : FLAGS_threads;
  const auto summary = pipeline::RunDemo(options);
  if (!summary.ok()) return Fail("demo", summary.status().message());
  std::cout << summary->report;
  return 0;
}

}  // namespace roughlabel::apps
