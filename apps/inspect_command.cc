// roughlabel inspect BAG [--json]
#include <iostream>

#include "commands.h"
#include "flags.h"
#include "roughlabel/pipeline/inspect_bag.h"

namespace roughlabel::apps {

int RunInspect(const Args& args) {
  const bool rig_only = args.empty() && !FLAGS_rig.empty();
  if (args.size() != 1 && !rig_only) {
    return Fail("inspect", "expected one bag: roughlabel inspect BAG [--rig R] [--json]");
  }
  if (!rig_only) {
    const auto summary = pipeline::InspectBag(args[0]);
    if (!summary.ok()) return Fail("inspect", summary.status().message());
    std::cout << (FLAGS_json ? pipeline::BagSummaryToJson(*summary)
                             : pipeline::FormatBagSummary(*summary));
  }
  // --rig: the IMU's gravity direction under the rig (and measured in the bag); text only.
  if (!FLAGS_rig.empty() && !FLAGS_json) {
    const auto gravity = pipeline::InspectRigGravity(FLAGS_rig, rig_only ? "" : args[0]);
    if (!gravity.ok()) return Fail("inspect", gravity.status().message());
    std::cout << pipeline::FormatRigGravity(*gravity);
    if (!rig_only) {
      const auto topics = pipeline::InspectRigTopics(FLAGS_rig, args[0]);
      if (!topics.ok()) return Fail("inspect", topics.status().message());
      std::cout << pipeline::FormatRigTopics(*topics);
    }
  }
  return 0;
}

}  // namespace roughlabel::apps
