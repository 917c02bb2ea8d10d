// PLACEHOLDER until its issue lands: the command reports that it is not available.
#include "commands.h"

namespace roughlabel::apps {

int RunEvaluate(const Args&) { return Fail("evaluate", "not implemented yet in this build"); }

}  // namespace roughlabel::apps
