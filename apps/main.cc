// roughlabel <command> [--flags]: one binary, one gflags namespace (SPEC §9).
#include <gflags/gflags.h>
#include <glog/logging.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <exception>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "command_help.h"
#include "commands.h"
#include "flags.h"
#include "library_noise.h"
#include "option_flags.h"
#include "roughlabel/core/version.h"
#include "roughlabel/io/library_logging.h"

#ifdef ROUGHLABEL_LIGHT
// roughlabel-light (apps/CMakeLists.txt) holds `roughness` only: the other commands are run by
// roughlabel-full, next to it.
#define HEAVY(run) nullptr
#else
#define HEAVY(run) run
#endif

namespace {

// Replaces this process with roughlabel-full (same arguments); returns only on failure.
[[maybe_unused]] int ExecFull(char** argv) {
  char path[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 32);
  if (n > 0) {
    path[n] = '\0';
    std::strcpy(std::strrchr(path, '/') + 1, "roughlabel-full");
    execv(path, argv);
  }
  std::cerr << "roughlabel: cannot run roughlabel-full next to this binary ("
            << std::strerror(errno) << "); reinstall roughlabel\n";
  return 1;
}

struct Command {
  int (*run)(const roughlabel::apps::Args&);
  const char* summary;
  std::vector<std::string> shared_flags;  // flags of apps/flags.cc (or another command) it reads
};

const std::vector<std::string> kTopics = {"topic_imu",
                                          "topic_odom",
                                          "topic_image",
                                          "topic_depth",
                                          "topic_camera_info",
                                          "topic_right_image",
                                          "topic_right_camera_info"};

std::vector<std::string> Shared(std::vector<std::string> flags, bool topics = false) {
  if (topics) flags.insert(flags.end(), kTopics.begin(), kTopics.end());
  flags.push_back("verbose");
  return flags;
}

const std::map<std::string, Command>& Commands() {
  using namespace roughlabel::apps;
  static const std::map<std::string, Command> commands = {
      {"inspect",
       {HEAVY(RunInspect),
        "inspect BAG [--rig R] [--json]: topics, counts, rates, stamp problems; "
        "with --rig the IMU's gravity direction in the robot frame",
        Shared({"rig", "json"})}},
      {"label",
       {HEAVY(RunLabel), "label --bag B --rig R --out DIR: roughness labels for every frame",
        Shared({"bag", "rig", "out", "overwrite", "threads"}, true)}},
      {"roughness",
       {RunRoughness, "roughness --input F --output G: point-to-plane roughness",
        Shared({"threads"})}},
      {"simulate",
       {HEAVY(RunSimulate), "simulate --out DIR: a synthetic session with ground truth",
        Shared({"out", "overwrite", "seed", "threads"}, true)}},
      {"calibrate",
       {HEAVY(RunCalibrate), "calibrate --bag B --rig R --out C.yaml: refine the rig",
        Shared({"bag", "rig", "out", "json", "threads"}, true)}},
      {"evaluate",
       {HEAVY(RunEvaluate), "evaluate --gt DIR --pred DIR: confusion matrix, IoU",
        Shared({"json"})}},
      {"dataset",
       {HEAVY(RunDataset), "dataset --labels DIR --out DIR: splits, weights, crops",
        Shared({"out", "overwrite", "seed", "num_classes", "ignore"})}},
      {"batch",
       {HEAVY(RunBatch),
        "batch --sessions sessions.yaml --out DIR [--jobs N] [--shard I/N] [--merge]: "
        "calibrate and label every session, then one dataset and a report; every label, "
        "calibrate and dataset flag applies to each session",
        Shared({"out", "rig", "threads", "seed"}, true)}},
      {"ablate",
       {HEAVY(RunAblate),
        "ablate --simulate_seeds 1,2,3 | --sessions F --variants A.flags,B.flags | DIR --out DIR: "
        "every variant over every session, scored; results.csv, results.md, plots",
        Shared({"out", "threads"}, true)}},
      {"demo",
       {HEAVY(RunDemo), "demo [--out DIR]: simulate, label and evaluate a short drive",
        Shared({"out", "overwrite", "seed", "threads"})}},
  };
  return commands;
}

void PrintUsage() {
  std::cerr << "usage: roughlabel <command> [--flags]   (roughlabel <command> --help)\n\n";
  for (const auto& [name, command] : Commands()) std::cerr << "  " << command.summary << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    PrintUsage();
    return argc < 2 ? 1 : 0;
  }
  if (std::strcmp(argv[1], "--version") == 0) {
    std::cout << "roughlabel " << roughlabel::kVersion << "\n";
    return 0;
  }
  const std::string name = argv[1];
  const auto it = Commands().find(name);
  if (it == Commands().end()) {
    std::cerr << "roughlabel: unknown command '" << name << "'\n";
    PrintUsage();
    return 1;
  }
  if (it->second.run == nullptr) return ExecFull(argv);
  // gflags sees "roughlabel-<command> --flags...": shift the command name out.
  const std::string program = std::string("roughlabel ") + name;
  std::vector<char*> rest;
  rest.push_back(const_cast<char*>(program.c_str()));
  for (int i = 2; i < argc; ++i) rest.push_back(argv[i]);
  int rest_argc = static_cast<int>(rest.size());
  char** rest_argv = rest.data();
  gflags::SetUsageMessage(it->second.summary);
  gflags::SetVersionString(roughlabel::kVersion);
  if (roughlabel::apps::WantsCommandHelp(argc, argv)) {
    roughlabel::apps::PrintCommandHelp(std::cout, name, it->second.summary,
                                       it->second.shared_flags);
    return 0;
  }
  roughlabel::apps::InstallLastResortHandlers(name);
  // gflags reports a bad flag itself (one line naming it, exit 1); --helpfull, --helpxml and
  // --version still work as gflags defines them.
  gflags::ParseCommandLineFlags(&rest_argc, &rest_argv, /*remove_flags=*/true);
  if (const std::string bad = roughlabel::apps::CheckSharedFlags(); !bad.empty()) {
    return roughlabel::apps::Fail(name, bad);
  }
  // Our messages first: the libraries' log output only with --verbose (library_noise.h).
  if (!FLAGS_verbose) roughlabel::apps::QuietLibraryStderr();
  roughlabel::io::SetLibraryLogging(FLAGS_verbose);
  FLAGS_logtostderr = true;
  if (!roughlabel::apps::FlagGiven("minloglevel")) {
    FLAGS_minloglevel = FLAGS_verbose ? 0 : 1;  // progress is printed by the commands
  }
  google::InitGoogleLogging(argv[0]);
  roughlabel::apps::Args args(rest_argv + 1, rest_argv + rest_argc);
  // Library code returns Status for bad input; an exception from a dependency (yaml-cpp,
  // OpenCV, rosbag, std::bad_alloc) still ends as the one-line reason and exit status 1.
  try {
    return it->second.run(args);
  } catch (const std::exception& e) {
    return roughlabel::apps::Fail(name, std::string("unexpected error: ") + e.what());
  } catch (...) {
    return roughlabel::apps::Fail(name, "unexpected error (unknown exception)");
  }
}
