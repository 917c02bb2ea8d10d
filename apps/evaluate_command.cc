// roughlabel evaluate --gt DIR --pred DIR [--num_classes 4 --ignore 4 --json [F]]  (SPEC §12)
// Every default is EvaluateOptions' (option_flags.h); --num_classes and --ignore are shared
// with `dataset`, whose DatasetOptions have the same defaults.
#include <iostream>

#include "commands.h"
#include "flags.h"
#include "option_flags.h"
#include "roughlabel/io/files.h"
#include "roughlabel/pipeline/evaluate_dirs.h"

namespace {
const roughlabel::pipeline::EvaluateOptions kDefaults;
}  // namespace

// (gflags type, flag, EvaluateOptions field, help)
#define EVALUATE_FLAGS(X)                                                                          \
  X(string, gt, gt_dir,                                                                            \
    "evaluate: ground-truth class images (directory of PNGs, label output directory, or simulate " \
    "output directory).")                                                                          \
  X(string, pred, pred_dir, "evaluate: predicted class images, same forms as --gt.")               \
  X(int32, num_classes, confusion.num_classes,                                                     \
    "evaluate/dataset: number of classes; the value num_classes is 'no information' (4 for "       \
    "coarse IMU classes, 36 for fine).")                                                           \
  X(int32, ignore, confusion.ignore_value,                                                         \
    "evaluate/dataset: ground-truth value left out of the metrics; -1 = num_classes (no "          \
    "information).")                                                                               \
  X(double, vehicle_width_m, vehicle_width_m,                                                      \
    "evaluate: vehicle width (m) for footprint precision/recall when --gt is a simulate folder "   \
    "with truth/footprint and --pred a label folder; a pixel is on the driven path within half "   \
    "of it from the driven centreline (1.4 = the simulated track). label --footprint metric: the " \
    "wheel tracks' distance (not given: the rig's vehicle_width_m, or 1.4).")                      \
  X(double, vehicle_length_m, vehicle_length_m,                                                    \
    "evaluate: vehicle length (m) for felt precision when --pred has labels_time/ (label "         \
    "--write_label_time): the seen ground must lie within half of it along the heading of where "  \
    "the robot was when the label's path point was driven (2.0 = the simulated wheelbase).")       \
  X(bool, allow_unpaired, allow_unpaired,                                                          \
    "evaluate: skip files present on one side only instead of failing.")                           \
  X(bool, skip_unpredicted, confusion.skip_unpredicted,                                            \
    "evaluate: leave out labeled ground-truth pixels the prediction has no class for, instead of " \
    "counting them wrong.")

EVALUATE_FLAGS(ROUGHLABEL_DEFINE_FLAG)
DEFINE_string(subdir, kDefaults.gt_subdir.c_str(),
              "evaluate: class-image subdirectory used when --gt/--pred is a label output "
              "directory (e.g. labels_p2p).");
DEFINE_string(gt_subdir, "", "evaluate: like --subdir, for --gt only.");
DEFINE_string(pred_subdir, "", "evaluate: like --subdir, for --pred only.");
DEFINE_string(json_file, "",
              "evaluate: also write the JSON metrics to this file (`--json F` does the same; "
              "`--json` alone prints JSON instead of the table).");

namespace roughlabel::apps {

int RunEvaluate(const Args& args) {
  std::string json_file = FLAGS_json_file;
  // gflags' --json is a bool shared with `inspect`: `--json F` leaves F as a positional.
  if (args.size() == 1 && FLAGS_json && json_file.empty()) {
    json_file = args[0];
  } else if (!args.empty()) {
    return Fail("evaluate", "unexpected argument '" + args[0] +
                                "'; usage: roughlabel evaluate --gt DIR --pred DIR [--json [F]]");
  }
  static const FieldFlags fields = {EVALUATE_FLAGS(ROUGHLABEL_FIELD_FLAG){"gt_subdir", "gt_subdir"},
                                    {"pred_subdir", "pred_subdir"}};
  pipeline::EvaluateOptions options;
  EVALUATE_FLAGS(ROUGHLABEL_SET_FIELD)
  options.gt_subdir = FLAGS_gt_subdir.empty() ? FLAGS_subdir : FLAGS_gt_subdir;
  options.pred_subdir = FLAGS_pred_subdir.empty() ? FLAGS_subdir : FLAGS_pred_subdir;
  // Labels other than the IMU's (p2p) cover part of the IMU mask: report how much.
  if (options.pred_subdir != io::kLabelsImuDir) options.coverage_subdir = io::kLabelsImuValueDir;
  const auto result = pipeline::EvaluateDirectories(options);
  if (!result.ok()) return Fail("evaluate", WithFlagNames(result.status().message(), fields));
  const std::string json = pipeline::EvaluationToJson(*result);
  if (!json_file.empty()) {
    const Status written = io::WriteFileAtomic(json_file, json);
    if (!written.ok()) return Fail("evaluate", written.message());
  }
  std::cout << (FLAGS_json && json_file.empty() ? json : pipeline::FormatEvaluation(*result));
  return 0;
}

}  // namespace roughlabel::apps
