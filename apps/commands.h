// Each `roughlabel <command>` is a function that takes the arguments after the command name
// (already parsed by gflags) and returns the process exit status. Commands only turn flags
// into Options structs, call the library, and print errors (one line, stderr).
#pragma once

#include <string>
#include <vector>

namespace roughlabel::apps {

using Args = std::vector<std::string>;  // positional arguments left after flag parsing

int RunInspect(const Args& args);
int RunLabel(const Args& args);
int RunRoughness(const Args& args);
int RunSimulate(const Args& args);
int RunCalibrate(const Args& args);
int RunEvaluate(const Args& args);
int RunDataset(const Args& args);
int RunDemo(const Args& args);
int RunBatch(const Args& args);
int RunAblate(const Args& args);

// Prints "roughlabel <command>: <message>" on stderr and returns 1.
int Fail(const std::string& command, const std::string& message);

}  // namespace roughlabel::apps
