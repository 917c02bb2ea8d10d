// `roughlabel evaluate --gt DIR --pred DIR`: metrics of thesis §5.1 / SPEC §12 over every pair
// of class images with the same name. Also compares two label sets (e.g. labels made with the
// nominal rig against labels made with the true rig): same call.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "roughlabel/core/status.h"
#include "roughlabel/evaluation/confusion.h"
#include "roughlabel/evaluation/felt_footprint.h"
#include "roughlabel/evaluation/footprint.h"
#include "roughlabel/evaluation/metrics.h"
#include "roughlabel/evaluation/range_confusion.h"
#include "roughlabel/io/label_layout.h"

namespace roughlabel::pipeline {

struct EvaluateOptions {
  // Each is one of: a directory of PNG class images; a `roughlabel label` output directory
  // (SPEC §10), whose <subdir>/ is used; a `roughlabel simulate` output directory, whose
  // truth/terrain_p2p_class/ is used when it has no <subdir>/.
  std::string gt_dir;
  std::string pred_dir;
  std::string gt_subdir = io::kLabelsImuDir;
  std::string pred_subdir = io::kLabelsImuDir;
  evaluation::ConfusionOptions confusion;  // num_classes, ignore value, skip_unpredicted
  // Files are paired by name (numeric names by value: 42.png pairs with 000042.png). By default
  // a name on one side only is an error; with this set such files are skipped and listed.
  bool allow_unpaired = false;
  // Footprint precision / recall (issue 20, evaluation/footprint.h), computed when gt_dir is a
  // `roughlabel simulate` folder with truth/footprint/ and pred_dir a label folder with
  // labels_imu_value/. A pixel is on the driven path within vehicle_width_m / 2 of the driven
  // centreline; 1.4 m is the simulated vehicle's track (sim/vehicle.h).
  double vehicle_width_m = 1.4;
  // Felt precision (evaluation/felt_footprint.h), computed when pred_dir also has labels_time/
  // (`label --write_label_time`): the seen ground must lie within vehicle_width_m / 2 sideways
  // and vehicle_length_m / 2 along the heading of where the robot was when the label's path
  // point was driven. 2 m: the simulated vehicle's wheelbase.
  double vehicle_length_m = 2.0;
  // Coverage (issue 20 part 0): when set and pred_dir/<coverage_subdir> holds float TIFFs
  // (a label folder's labels_imu_value: NaN = no label), the share of those labeled pixels
  // that the prediction gave a class. Scores inside the labels say how good the classes are;
  // coverage says how many pixels have one.
  std::string coverage_subdir;

  // `confusion.num_classes` in 1..65535, `confusion.ignore_value` >= -1, vehicle_width_m in
  // (0, 10] m, vehicle_length_m in (0, 20] m.
  Status Check() const;
};

struct ImageEvaluation {
  std::string name;  // pairing key
  std::string gt_path;
  std::string pred_path;
  evaluation::PairCounts counts;
};

struct Coverage {
  int64_t labeled = 0;  // pixels labeled in <coverage_subdir>
  int64_t valued = 0;   // ... that the prediction gave a class
  std::optional<double> fraction() const;
};

struct EvaluationResult {
  std::string gt_dir;  // directories actually read
  std::string pred_dir;
  int num_classes = 0;
  int ignore_value = 0;
  evaluation::ConfusionMatrix confusion;
  evaluation::EvaluationMetrics metrics;
  std::vector<ImageEvaluation> images;  // in pairing order
  std::vector<std::string> unpaired;    // paths present on one side only (allow_unpaired)
  std::optional<evaluation::FootprintCounts> footprint;  // see EvaluateOptions
  std::optional<evaluation::FeltCounts> felt;            // see EvaluateOptions
  // Per range bin of the seen ground point (issue 20), when gt_dir is a `roughlabel simulate`
  // folder with truth/range/: the same pixels as `confusion`, split by range.
  std::optional<evaluation::RangeConfusion> range_confusion;
  std::vector<evaluation::EvaluationMetrics> range_metrics;  // one per bin, when computed
  std::optional<Coverage> coverage;                          // see EvaluateOptions
  double vehicle_width_m = 0.0;
  double vehicle_length_m = 0.0;
};

// True when `sim_dir` has footprint truth and `label_dir` a labels_imu_value/ folder.
bool HasFootprintInputs(const std::string& sim_dir, const std::string& label_dir);
// Footprint counts over every labeled frame of `label_dir` (its labels_imu_value/NNNNNN.tiff:
// NaN = no label) against `sim_dir`'s truth/footprint/ and truth/range/ of the same index. A
// labeled frame without truth is an error naming the file.
StatusOr<evaluation::FootprintCounts> EvaluateFootprint(const std::string& sim_dir,
                                                        const std::string& label_dir,
                                                        double vehicle_width_m);

// True when `label_dir` has labels_time/ and `sim_dir` truth/range/, truth/frames.csv,
// truth/trajectory.csv and truth/rig.yaml.
bool HasFeltInputs(const std::string& sim_dir, const std::string& label_dir);
// Felt counts over every frame of `label_dir`'s labels_time/ (seconds after frames.csv's
// corrected stamp) against the true camera poses, camera and path of `sim_dir`. A frame
// without truth or without a frames.csv row is an error naming the file.
StatusOr<evaluation::FeltCounts> EvaluateFelt(const std::string& sim_dir,
                                              const std::string& label_dir,
                                              const evaluation::FeltOptions& options);

// The point-to-plane labels of label folder `label_dir` against simulate folder `sim_dir`'s
// truth/terrain_p2p_class/, scored inside the labels (issue 20 part 0): pixels the truth marks
// no-information are ignored, pixels the p2p labels leave without a class are skipped (so
// coverage, reported beside, is not counted as error), frames without p2p labels are skipped.
// With per-range metrics and coverage against labels_imu_value/. The demo and `ablate` use it.
StatusOr<EvaluationResult> EvaluateP2PLabels(const std::string& sim_dir,
                                             const std::string& label_dir);

// Errors name the file: unreadable images, mismatched sizes, values outside the class range,
// missing pairs, no pairs at all.
StatusOr<EvaluationResult> EvaluateDirectories(const EvaluateOptions& options);

// The table for people: directories, image count, FormatMetricsReport.
std::string FormatEvaluation(const EvaluationResult& result);

// JSON with the keys of SPEC §12: "global_acc", "class_avg_acc", "mean_iou", "per_class_iou",
// "confusion", "confusion_normalized", "pixels" (undefined values are null), plus
// "per_class_acc", "absent_classes", "unpredicted", "unpredicted_per_class", "num_classes",
// "ignore", "gt_dir", "pred_dir", "images", "per_image", "unpaired", and "footprint" (when
// computed: vehicle_width_m, images, labeled_unscored, bins [{range, low_m, precision, recall,
// labeled, labeled_on_path, driven, driven_labeled}], all), "felt" (when computed:
// vehicle_width_m, vehicle_length_m, images, untimed, unscored, bins [{range, low_m,
// precision, timed, felt}], all), "range_bins" (when computed:
// [{range, low_m, pixels, global_acc, class_avg_acc, mean_iou, per_class_iou}]) and
// "coverage" ({labeled, valued, fraction}).
std::string EvaluationToJson(const EvaluationResult& result);

}  // namespace roughlabel::pipeline
