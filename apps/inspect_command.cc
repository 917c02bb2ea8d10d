// roughlabel inspect BAG [--json]
#include <iostream>

#include "commands.h"
#include "flags.h"
#include "roughlabel/pipeline/inspect_bag.h"

namespace roughlabel::apps {

int RunInspect(const Args& args) {
  if (args.size() != 1) return Fail("inspect", "expected one bag: roughlabel inspect BAG [--json]");
  const auto summary = pipeline::InspectBag(args[0]);
  if (!summary.ok()) return Fail("inspect", summary.status().message());
  std::cout << (FLAGS_json ? pipeline::BagSummaryToJson(*summary)
                           : pipeline::FormatBagSummary(*summary));
  return 0;
}

}  // namespace roughlabel::apps
