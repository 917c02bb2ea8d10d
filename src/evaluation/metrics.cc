#include "roughlabel/evaluation/metrics.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace roughlabel::evaluation {

EvaluationMetrics ComputeMetrics(const ConfusionMatrix& matrix) {
  const int n = matrix.num_classes();
  EvaluationMetrics m;
  m.num_classes = n;
  m.pixels = matrix.Total();
  m.correct = matrix.Correct();
  m.confusion.assign(n, std::vector<int64_t>(n, 0));
  m.confusion_normalized.assign(n, std::vector<std::optional<double>>(n));
  m.classes.resize(n);
  double acc_sum = 0.0, iou_sum = 0.0;
  int acc_count = 0, iou_count = 0;
  for (int i = 0; i < n; ++i) {
    ClassMetrics& c = m.classes[i];
    c.gt_pixels = matrix.RowTotal(i);
    c.predicted_pixels = matrix.ColumnTotal(i);
    c.true_positives = matrix.count(i, i);
    c.unpredicted = matrix.unpredicted(i);
    m.unpredicted += c.unpredicted;
    c.absent = c.gt_pixels == 0 && c.predicted_pixels == 0;
    for (int j = 0; j < n; ++j) {
      m.confusion[i][j] = matrix.count(i, j);
      if (c.gt_pixels > 0) {
        m.confusion_normalized[i][j] =
            static_cast<double>(matrix.count(i, j)) / static_cast<double>(c.gt_pixels);
      }
    }
    if (c.gt_pixels > 0) {
      c.accuracy = static_cast<double>(c.true_positives) / static_cast<double>(c.gt_pixels);
      acc_sum += *c.accuracy;
      ++acc_count;
    }
    // Eq. 5.2 as intended: TP / (TP + FP + FN) = n_ii / (t_i + Σ_j n_ji − n_ii).
    const int64_t union_pixels = c.gt_pixels + c.predicted_pixels - c.true_positives;
    if (union_pixels > 0) {
      c.iou = static_cast<double>(c.true_positives) / static_cast<double>(union_pixels);
      iou_sum += *c.iou;
      ++iou_count;
    }
  }
  if (m.pixels > 0) {
    m.global_accuracy = static_cast<double>(m.correct) / static_cast<double>(m.pixels);
  }
  if (acc_count > 0) m.class_average_accuracy = acc_sum / acc_count;  // eq. 5.1
  if (iou_count > 0) m.mean_iou = iou_sum / iou_count;
  return m;
}

namespace {

std::string Num(const std::optional<double>& v, int width, int precision) {
  char buf[64];
  if (v) {
    std::snprintf(buf, sizeof(buf), "%*.*f", width, precision, *v);
  } else {
    std::snprintf(buf, sizeof(buf), "%*s", width, "-");
  }
  return buf;
}

std::string Pad(const std::string& s, int width) {
  if (static_cast<int>(s.size()) >= width) return s;
  return std::string(width - s.size(), ' ') + s;
}

}  // namespace

std::string FormatMetricsReport(const EvaluationMetrics& m) {
  std::ostringstream out;
  out << "pixels " << m.pixels << " (unpredicted, counted wrong: " << m.unpredicted << ")\n";
  out << "Global Acc " << Num(m.global_accuracy, 0, 5) << "   Class Avg Acc "
      << Num(m.class_average_accuracy, 0, 5) << "   Mean IoU " << Num(m.mean_iou, 0, 5) << "\n\n";
  out << "class   accuracy       IoU   gt pixels   predicted  unpredicted\n";
  for (int i = 0; i < m.num_classes; ++i) {
    const ClassMetrics& c = m.classes[i];
    out << Pad(std::to_string(i), 5) << "  ";
    if (c.absent) {
      out << "  absent from ground truth and prediction\n";
      continue;
    }
    out << Num(c.accuracy, 9, 4) << " " << Num(c.iou, 9, 4) << " "
        << Pad(std::to_string(c.gt_pixels), 11) << " "
        << Pad(std::to_string(c.predicted_pixels), 11) << " "
        << Pad(std::to_string(c.unpredicted), 12) << "\n";
  }
  out << "\nconfusion (rows: ground truth, columns: prediction, row-normalised)\n";
  for (int i = 0; i < m.num_classes; ++i) {
    out << Pad(std::to_string(i), 5) << " [";
    for (int j = 0; j < m.num_classes; ++j) out << Num(m.confusion_normalized[i][j], 8, 4);
    out << " ]\n";
  }
  return out.str();
}

std::string FormatComparisonTable(const std::vector<std::string>& names,
                                  const std::vector<EvaluationMetrics>& results) {
  CHECK_EQ(names.size(), results.size());
  size_t name_width = 5;
  int num_classes = 0;
  for (const auto& s : names) name_width = std::max(name_width, s.size());
  for (const auto& r : results) num_classes = std::max(num_classes, r.num_classes);
  std::ostringstream out;
  out << std::string(name_width, ' ').replace(0, 5, "Model") << "  Global Acc  Class Avg Acc"
      << "  Mean IoU";
  for (int i = 0; i < num_classes; ++i) out << Pad("Class " + std::to_string(i), 9);
  out << "\n";
  for (size_t k = 0; k < names.size(); ++k) {
    const EvaluationMetrics& r = results[k];
    out << names[k] << std::string(name_width - names[k].size(), ' ') << "  "
        << Num(r.global_accuracy, 10, 5) << "  " << Num(r.class_average_accuracy, 13, 5) << "  "
        << Num(r.mean_iou, 8, 5);
    for (int i = 0; i < num_classes; ++i) {
      std::optional<double> iou;
      if (i < r.num_classes) iou = r.classes[i].iou;
      out << Num(iou, 9, 4);
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace roughlabel::evaluation
