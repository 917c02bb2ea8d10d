// Helpers for tests: temporary directories, the roughlabel binary, test data.
#pragma once

#include <string>

namespace testing {
class TestEventListener;
}

namespace roughlabel::testing_util {

// A fresh empty directory under the system temp dir, unique to this test and process. It is
// removed when the test program ends with every test passed (e2e sessions are hundreds of MB,
// and a CI disk fills up), and kept when a test failed, or when $ROUGHLABEL_KEEP_TEST_DIRS is
// set, so that a failure can be inspected.
std::string MakeTempDir(const std::string& name);
// The gtest listener that removes MakeTempDir's directories at the end of a passing run;
// test_main.cc appends it.
::testing::TestEventListener* NewTempDirCleaner();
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
