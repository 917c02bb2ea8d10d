// `roughlabel <command> --help`: the command's usage line and its own flags, not the ~480
// flags of glog, gflags and Ceres that share the binary (those: --helpfull).
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace roughlabel::apps {

// Whether the arguments after the command ask for help (--help, -help, -h, --helpshort).
bool WantsCommandHelp(int argc, char** argv);

// The usage line, then "<command> flags:" (those defined in apps/<command>_command.cc) and
// "shared flags:" (`shared`, defined elsewhere in apps/), one line each: name, type, default
// and help. Flags are sorted by name within a group.
void PrintCommandHelp(std::ostream& out, const std::string& command, const std::string& usage,
                      const std::vector<std::string>& shared);

}  // namespace roughlabel::apps
