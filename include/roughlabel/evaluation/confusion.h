// Pixel-wise confusion counts between a ground-truth and a predicted class image (thesis §5.1,
// SPEC §12). Pure: images in, counts out; callers add the file names to errors.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "roughlabel/core/status.h"

namespace roughlabel::evaluation {

struct ConfusionOptions {
  // Valid classes are 0 .. num_classes-1; the value num_classes is "no information" (SPEC §6).
  int num_classes = 4;
  // Ground-truth value whose pixels are left out of every metric; -1 means num_classes (the
  // no-information value). `--ignore`.
  int ignore_value = -1;
  // By default a labeled ground-truth pixel that the prediction leaves without a class
  // (no-information value or the ignore value) counts as wrong. With this set such pixels are
  // left out instead (score only where both sides have a label).
  bool skip_unpredicted = false;

  int EffectiveIgnore() const { return ignore_value < 0 ? num_classes : ignore_value; }
  // num_classes in 1..65535, ignore_value >= -1.
  Status Check() const;
};

// n_ij = number of pixels of ground-truth class i predicted as class j (thesis §5.1), with one
// extra column j = num_classes for labeled pixels that the prediction left unlabeled. Those
// pixels belong to t_i (they are false negatives) but to no column total.
class ConfusionMatrix {
 public:
  explicit ConfusionMatrix(int num_classes = 4);

  int num_classes() const { return num_classes_; }
  // pred in [0, num_classes]; pred == num_classes is "unpredicted".
  int64_t count(int gt, int pred) const { return counts_[Offset(gt, pred)]; }
  int64_t unpredicted(int gt) const { return count(gt, num_classes_); }
  int64_t RowTotal(int gt) const;       // t_i = Σ_j n_ij, unpredicted included
  int64_t ColumnTotal(int pred) const;  // Σ_i n_ij, pred < num_classes
  int64_t Total() const;                // every counted pixel
  int64_t Correct() const;              // Σ_i n_ii

  void Add(int gt, int pred, int64_t n = 1) { counts_[Offset(gt, pred)] += n; }
  // Adds another matrix with the same number of classes (CHECKed).
  void Merge(const ConfusionMatrix& other);

 private:
  size_t Offset(int gt, int pred) const;
  int num_classes_;
  std::vector<int64_t> counts_;  // num_classes rows x (num_classes + 1) columns
};

// What one image pair contributed.
struct PairCounts {
  int64_t pixels = 0;       // counted pixels (ground truth labeled, not skipped)
  int64_t correct = 0;      // of which predicted right
  int64_t ignored = 0;      // ground truth == ignore value
  int64_t unpredicted = 0;  // counted as wrong (or skipped, with skip_unpredicted)
};

// Adds one image pair to `matrix`. Both images: single channel, CV_8U or CV_16U, same size.
// Errors (what and where, no file name): size or type mismatch; a ground-truth value outside
// [0, num_classes) that is not the ignore value; a predicted value outside [0, num_classes]
// that is not the ignore value.
StatusOr<PairCounts> AccumulateConfusion(const cv::Mat& gt, const cv::Mat& pred,
                                         const ConfusionOptions& options, ConfusionMatrix* matrix);

// Checks that `labels` is a single-channel 8/16-bit image whose values are in [0, num_classes]
// or equal to `ignore_value`; `what` names the image in the error ("ground truth").
Status CheckClassImage(const cv::Mat& labels, int num_classes, int ignore_value, const char* what);

}  // namespace roughlabel::evaluation
