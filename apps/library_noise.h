// Keeping the libraries' log output off stderr, so that a failure's one-line reason is the
// first stderr line (issue 15). Without --verbose, file descriptor 2 — where libpng, PCL,
// rospack/pluginlib, glog and Ceres write — goes to /dev/null, while std::cerr, which carries
// every message of roughlabel's own (apps and library), keeps writing to the real stderr.
// A failed CHECK (glog FATAL), a crash signal and an uncaught exception still end as one line
// on the real stderr.
#pragma once

#include <string>

namespace roughlabel::apps {

// For every run: std::terminate (an exception escaping a thread or a destructor) prints
// "roughlabel <command>: unexpected error: <what>" and exits 1; a crash signal prints
// "roughlabel <command>: crashed (signal N) ..." before the default action.
void InstallLastResortHandlers(const std::string& command);

// Without --verbose: the libraries' stderr to /dev/null, std::cerr and glog FATAL messages to
// the real stderr. Returns false (and changes nothing) when a descriptor cannot be duplicated.
bool QuietLibraryStderr();

}  // namespace roughlabel::apps
