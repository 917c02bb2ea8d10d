// roughlabel <command> [--flags]: one binary, one gflags namespace (SPEC §9).
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cstring>
#include <exception>
#include <iostream>
#include <map>
#include <string>

#include "commands.h"
#include "roughlabel/core/version.h"

namespace {

struct Command {
  int (*run)(const roughlabel::apps::Args&);
  const char* summary;
};

const std::map<std::string, Command>& Commands() {
  using namespace roughlabel::apps;
  static const std::map<std::string, Command> commands = {
      {"inspect",
       {RunInspect,
        "inspect BAG [--rig R] [--json]: topics, counts, rates, stamp problems; "
        "with --rig the IMU's gravity direction in the robot frame"}},
      {"label", {RunLabel, "label --bag B --rig R --out DIR: roughness labels for every frame"}},
      {"roughness", {RunRoughness, "roughness --input F --output G: point-to-plane roughness"}},
      {"simulate", {RunSimulate, "simulate --out DIR: a synthetic session with ground truth"}},
      {"calibrate", {RunCalibrate, "calibrate --bag B --rig R --out C.yaml: refine the rig"}},
      {"evaluate", {RunEvaluate, "evaluate --gt DIR --pred DIR: confusion matrix, IoU"}},
      {"dataset", {RunDataset, "dataset --labels DIR --out DIR: splits, weights, crops"}},
      {"demo", {RunDemo, "demo [--out DIR]: simulate, label and evaluate a short drive"}},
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
  // gflags sees "roughlabel-<command> --flags...": shift the command name out.
  const std::string program = std::string("roughlabel ") + name;
  std::vector<char*> rest;
  rest.push_back(const_cast<char*>(program.c_str()));
  for (int i = 2; i < argc; ++i) rest.push_back(argv[i]);
  int rest_argc = static_cast<int>(rest.size());
  char** rest_argv = rest.data();
  gflags::SetUsageMessage(it->second.summary);
  gflags::SetVersionString(roughlabel::kVersion);
  gflags::ParseCommandLineFlags(&rest_argc, &rest_argv, /*remove_flags=*/true);
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = 1;  // warnings and errors only; progress is printed by the commands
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
