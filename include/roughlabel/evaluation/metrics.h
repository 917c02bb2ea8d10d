// Segmentation metrics of thesis §5.1 / SPEC §12 from a confusion matrix, and the readable
// tables printed by `roughlabel evaluate` and the demo.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "roughlabel/evaluation/confusion.h"

namespace roughlabel::evaluation {

struct ClassMetrics {
  int64_t gt_pixels = 0;         // t_i = Σ_j n_ij (unpredicted pixels included)
  int64_t predicted_pixels = 0;  // Σ_j n_ji
  int64_t true_positives = 0;    // n_ii
  int64_t unpredicted = 0;       // labeled pixels of class i left without a prediction
  // n_ii / t_i; empty when t_i = 0 (the class is not in the ground truth).
  std::optional<double> accuracy;
  // n_ii / (t_i + Σ_j n_ji − n_ii) (eq. 5.2 as intended); empty when the union is empty.
  std::optional<double> iou;
  // Absent from both sides (t_i = 0 and Σ_j n_ji = 0): reported as such, averaged nowhere.
  bool absent = true;
};

struct EvaluationMetrics {
  int num_classes = 0;
  int64_t pixels = 0;       // counted pixels
  int64_t correct = 0;      // Σ_i n_ii
  int64_t unpredicted = 0;  // counted pixels the prediction left unlabeled (wrong)
  // correct / pixels; empty when no pixel was counted (e.g. all ground truth ignored).
  std::optional<double> global_accuracy;
  // Eq. 5.1, (1/n) Σ_i n_ii / t_i over the n classes with t_i > 0.
  std::optional<double> class_average_accuracy;
  // Mean of the per-class IoU over the classes whose union is not empty (a class that is
  // only predicted, never true, has IoU 0 and is included).
  std::optional<double> mean_iou;
  std::vector<ClassMetrics> classes;
  std::vector<std::vector<int64_t>> confusion;  // n_ij, num_classes x num_classes
  // n_ij / t_i; a row whose t_i = 0 is empty (nullopt entries).
  std::vector<std::vector<std::optional<double>>> confusion_normalized;
};

EvaluationMetrics ComputeMetrics(const ConfusionMatrix& matrix);

// A multi-line report: summary line, per-class table (accuracy, IoU, pixels, "absent"), and
// the row-normalised confusion matrix, in the style of the thesis's tables.
std::string FormatMetricsReport(const EvaluationMetrics& metrics);

// One row per named result, columns as thesis Table 5.5: Global Acc, Class Avg Acc, Mean IoU,
// then the per-class IoU ("-" when absent/undefined).
std::string FormatComparisonTable(const std::vector<std::string>& names,
                                  const std::vector<EvaluationMetrics>& results);

}  // namespace roughlabel::evaluation
