// roughlabel evaluate --gt DIR --pred DIR [--num_classes 4 --ignore 4 --json [F]]  (SPEC §12)
#include <iostream>

#include "commands.h"
#include "flags.h"
#include "roughlabel/io/files.h"
#include "roughlabel/pipeline/evaluate_dirs.h"

DEFINE_string(gt, "",
              "evaluate: ground-truth class images (directory of PNGs, label output "
              "directory, or simulate output directory).");
DEFINE_string(pred, "", "evaluate: predicted class images, same forms as --gt.");
DEFINE_int32(num_classes, 4,
             "evaluate/dataset: number of classes; the value num_classes is "
             "'no information' (4 for coarse IMU classes, 36 for fine).");
DEFINE_int32(ignore, -1,
             "evaluate/dataset: ground-truth value left out of the metrics; "
             "-1 = num_classes (no information).");
DEFINE_string(subdir, "labels_imu",
              "evaluate: class-image subdirectory used when --gt/--pred "
              "is a label output directory (e.g. labels_p2p).");
DEFINE_string(gt_subdir, "", "evaluate: like --subdir, for --gt only.");
DEFINE_string(pred_subdir, "", "evaluate: like --subdir, for --pred only.");
DEFINE_string(json_file, "",
              "evaluate: also write the JSON metrics to this file "
              "(`--json F` does the same; `--json` alone prints JSON instead of the table).");
DEFINE_bool(allow_unpaired, false,
            "evaluate: skip files present on one side only instead of "
            "failing.");
DEFINE_bool(skip_unpredicted, false,
            "evaluate: leave out labeled ground-truth pixels the "
            "prediction has no class for, instead of counting them wrong.");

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
  pipeline::EvaluateOptions options;
  options.gt_dir = FLAGS_gt;
  options.pred_dir = FLAGS_pred;
  options.gt_subdir = FLAGS_gt_subdir.empty() ? FLAGS_subdir : FLAGS_gt_subdir;
  options.pred_subdir = FLAGS_pred_subdir.empty() ? FLAGS_subdir : FLAGS_pred_subdir;
  options.confusion.num_classes = FLAGS_num_classes;
  options.confusion.ignore_value = FLAGS_ignore;
  options.confusion.skip_unpredicted = FLAGS_skip_unpredicted;
  options.allow_unpaired = FLAGS_allow_unpaired;
  const auto result = pipeline::EvaluateDirectories(options);
  if (!result.ok()) return Fail("evaluate", result.status().message());
  const std::string json = pipeline::EvaluationToJson(*result);
  if (!json_file.empty()) {
    const Status written = io::WriteFileAtomic(json_file, json);
    if (!written.ok()) return Fail("evaluate", written.message());
  }
  std::cout << (FLAGS_json && json_file.empty() ? json : pipeline::FormatEvaluation(*result));
  return 0;
}

}  // namespace roughlabel::apps
