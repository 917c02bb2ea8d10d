// PLACEHOLDER until its issue lands: the command reports that it is not available.
#include "commands.h"

namespace roughlabel::apps {

int RunCalibrate(const Args&) { return Fail("calibrate", "not implemented yet in this build"); }

}  // namespace roughlabel::apps
