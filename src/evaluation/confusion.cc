#include "roughlabel/evaluation/confusion.h"

#include <sstream>
#include <string>

namespace roughlabel::evaluation {

ConfusionMatrix::ConfusionMatrix(int num_classes)
    : num_classes_(num_classes),
      counts_(static_cast<size_t>(num_classes) * static_cast<size_t>(num_classes + 1), 0) {
  CHECK_GT(num_classes, 0);
}

size_t ConfusionMatrix::Offset(int gt, int pred) const {
  DCHECK(gt >= 0 && gt < num_classes_ && pred >= 0 && pred <= num_classes_);
  return static_cast<size_t>(gt) * static_cast<size_t>(num_classes_ + 1) +
         static_cast<size_t>(pred);
}

int64_t ConfusionMatrix::RowTotal(int gt) const {
  int64_t total = 0;
  for (int j = 0; j <= num_classes_; ++j) total += count(gt, j);
  return total;
}

int64_t ConfusionMatrix::ColumnTotal(int pred) const {
  int64_t total = 0;
  for (int i = 0; i < num_classes_; ++i) total += count(i, pred);
  return total;
}

int64_t ConfusionMatrix::Total() const {
  int64_t total = 0;
  for (int64_t c : counts_) total += c;
  return total;
}

int64_t ConfusionMatrix::Correct() const {
  int64_t total = 0;
  for (int i = 0; i < num_classes_; ++i) total += count(i, i);
  return total;
}

void ConfusionMatrix::Merge(const ConfusionMatrix& other) {
  CHECK_EQ(num_classes_, other.num_classes_);
  for (size_t k = 0; k < counts_.size(); ++k) counts_[k] += other.counts_[k];
}

namespace {

std::string Describe(const cv::Mat& m) {
  std::ostringstream s;
  s << m.cols << "x" << m.rows << " with " << m.channels() << " channel(s) of depth "
    << (m.depth() == CV_8U    ? "8U"
        : m.depth() == CV_16U ? "16U"
                              : "other");
  return s.str();
}

bool IsClassImageType(const cv::Mat& m) {
  return m.channels() == 1 && (m.depth() == CV_8U || m.depth() == CV_16U);
}

inline int At(const cv::Mat& m, int r, int c) {
  return m.depth() == CV_8U ? m.at<uint8_t>(r, c) : m.at<uint16_t>(r, c);
}

}  // namespace

Status CheckClassImage(const cv::Mat& labels, int num_classes, int ignore_value, const char* what) {
  if (labels.empty()) return Status::Error(std::string(what) + " image is empty");
  if (!IsClassImageType(labels)) {
    return Status::Error(std::string(what) + " is " + Describe(labels) +
                         ", expected a single-channel 8- or 16-bit class image");
  }
  for (int r = 0; r < labels.rows; ++r) {
    for (int c = 0; c < labels.cols; ++c) {
      const int v = At(labels, r, c);
      if (v > num_classes && v != ignore_value) {
        std::ostringstream s;
        s << what << " has value " << v << " at pixel (x=" << c << ", y=" << r
          << "), outside the class range 0.." << num_classes - 1
          << " (no information = " << num_classes << ", ignore = " << ignore_value
          << "); check --num_classes / --ignore";
        return Status::Error(s.str());
      }
    }
  }
  return Status::Ok();
}

StatusOr<PairCounts> AccumulateConfusion(const cv::Mat& gt, const cv::Mat& pred,
                                         const ConfusionOptions& options, ConfusionMatrix* matrix) {
  CHECK(matrix != nullptr);
  CHECK_EQ(matrix->num_classes(), options.num_classes);
  const int n = options.num_classes;
  const int ignore = options.EffectiveIgnore();
  if (gt.empty() || !IsClassImageType(gt)) {
    return Status::Error("ground truth is " + Describe(gt) +
                         ", expected a single-channel 8- or 16-bit class image");
  }
  if (pred.empty() || !IsClassImageType(pred)) {
    return Status::Error("prediction is " + Describe(pred) +
                         ", expected a single-channel 8- or 16-bit class image");
  }
  if (gt.size() != pred.size()) {
    return Status::Error("size mismatch: ground truth is " + Describe(gt) + ", prediction is " +
                         Describe(pred));
  }
  // Validate first so that an error leaves `matrix` untouched.
  ConfusionMatrix local(n);
  PairCounts counts;
  for (int r = 0; r < gt.rows; ++r) {
    for (int c = 0; c < gt.cols; ++c) {
      const int g = At(gt, r, c);
      const int p = At(pred, r, c);
      if (g == ignore) {
        ++counts.ignored;
        continue;
      }
      if (g < 0 || g >= n) {
        std::ostringstream s;
        s << "ground truth has value " << g << " at pixel (x=" << c << ", y=" << r
          << "), outside the class range 0.." << n - 1 << " and not the ignore value " << ignore
          << "; check --num_classes / --ignore";
        return Status::Error(s.str());
      }
      int column = p;
      if (p == n || (p == ignore && ignore > n)) {
        column = n;
      } else if (p < 0 || p > n) {
        std::ostringstream s;
        s << "prediction has value " << p << " at pixel (x=" << c << ", y=" << r
          << "), outside the class range 0.." << n - 1 << " (no information = " << n
          << ", ignore = " << ignore << "); check --num_classes / --ignore";
        return Status::Error(s.str());
      }
      if (column == n) {
        ++counts.unpredicted;
        if (options.skip_unpredicted) continue;
      }
      ++counts.pixels;
      if (column == g) ++counts.correct;
      local.Add(g, column);
    }
  }
  matrix->Merge(local);
  return counts;
}

}  // namespace roughlabel::evaluation
