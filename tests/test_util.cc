#include "tests/test_util.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <vector>

namespace roughlabel::testing_util {
namespace fs = std::filesystem;

namespace {
std::mutex g_temp_dirs_mutex;
std::vector<fs::path>& TempDirs() {
  static std::vector<fs::path> dirs;
  return dirs;
}

class TempDirCleaner : public testing::EmptyTestEventListener {
  void OnTestProgramEnd(const testing::UnitTest& unit_test) override {
    if (!unit_test.Passed() || std::getenv("ROUGHLABEL_KEEP_TEST_DIRS") != nullptr) return;
    std::lock_guard<std::mutex> lock(g_temp_dirs_mutex);
    for (const fs::path& dir : TempDirs()) {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
    TempDirs().clear();
  }
};
}  // namespace

testing::TestEventListener* NewTempDirCleaner() { return new TempDirCleaner; }

std::string MakeTempDir(const std::string& name) {
  const testing::TestInfo* info = testing::UnitTest::GetInstance()->current_test_info();
  std::string test = info ? std::string(info->test_suite_name()) + "." + info->name() : "test";
  const fs::path dir = fs::temp_directory_path() /
                       ("roughlabel_" + test + "_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::lock_guard<std::mutex> lock(g_temp_dirs_mutex);
    TempDirs().push_back(dir);
  }
  return dir.string();
}

std::string RoughlabelBinary() {
  const char* bin = std::getenv("ROUGHLABEL_BIN");
  return bin ? bin : "roughlabel";
}

std::string TestDataPath(const std::string& name) {
  return std::string(ROUGHLABEL_SOURCE_DIR) + "/tests/data/" + name;
}

static std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CommandResult RunShell(const std::string& command) {
  const std::string base =
      fs::temp_directory_path() /
      ("roughlabel_cmd_" + std::to_string(getpid()) + "_" + std::to_string(std::rand()));
  const std::string full = command + " > '" + base + ".out' 2> '" + base + ".err' < /dev/null";
  const int status = std::system(full.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.stdout_text = Slurp(base + ".out");
  result.stderr_text = Slurp(base + ".err");
  fs::remove(base + ".out");
  fs::remove(base + ".err");
  return result;
}

CommandResult RunRoughlabel(const std::string& args) {
  return RunShell("'" + RoughlabelBinary() + "' " + args);
}

}  // namespace roughlabel::testing_util
