// PLACEHOLDER until io lands.
#include "commands.h"

namespace roughlabel::apps {

int RunInspect(const Args&) { return Fail("inspect", "not implemented yet in this build"); }

}  // namespace roughlabel::apps
