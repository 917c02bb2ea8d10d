// Helpers for tests: temporary directories, the roughlabel binary, test data.
#pragma once

#include <string>

namespace roughlabel::testing_util {

// A fresh empty directory under the system temp dir, unique to this test and process. It is
// left in place after the test so that a failure can be inspected.
std::string MakeTempDir(const std::string& name);
// Path of the `roughlabel` binary (from $ROUGHLABEL_BIN, set by CTest).
std::string RoughlabelBinary();
// tests/data/<name> in the source tree.
std::string TestDataPath(const std::string& name);

struct CommandResult {
  int exit_code = -1;
  std::string stdout_text;
  std::string stderr_text;
};
// Runs `roughlabel <args>` through /bin/sh, capturing stdout and stderr.
CommandResult RunRoughlabel(const std::string& args);
// Runs a shell command, capturing stdout and stderr.
CommandResult RunShell(const std::string& command);

}  // namespace roughlabel::testing_util
