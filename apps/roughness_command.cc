// PLACEHOLDER until its issue lands: the command reports that it is not available.
#include "commands.h"

namespace roughlabel::apps {

int RunRoughness(const Args&) { return Fail("roughness", "not implemented yet in this build"); }

}  // namespace roughlabel::apps
