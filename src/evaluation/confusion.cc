#include "roughlabel/evaluation/confusion.h"

#include <sstream>
#include <string>

#include "roughlabel/core/options_check.h"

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

namespace {

// The per-pixel loop, on row pointers with lookup tables from value to row / column; the only
// branches are the (spatially coherent) ignore test and one error test, the message is built
// after the loop. About 0.6 ns/pixel CPU, on par with an unvalidated Mat::at loop
// (bench/evaluation_bench.cc).
template <typename T>
std::vector<int> ValueTable(int n, int ignore, bool ground_truth) {
  // Ground truth: row, kIgnored or kInvalid. Prediction: column (n = unpredicted) or kInvalid.
  std::vector<int> table(size_t{1} << (8 * sizeof(T)), -2);
  for (size_t v = 0; v < table.size(); ++v) {
    const int value = static_cast<int>(v);
    if (ground_truth) {
      if (value == ignore) {
        table[v] = -1;
      } else if (value < n) {
        table[v] = value;
      }
    } else if (value == n || (value == ignore && ignore > n)) {
      table[v] = n;
    } else if (value < n) {
      table[v] = value;
    }
  }
  return table;
}

template <typename G, typename P>
Status CountPair(const cv::Mat& gt, const cv::Mat& pred, const ConfusionOptions& options,
                 ConfusionMatrix* local, PairCounts* counts) {
  const int n = options.num_classes;
  const int ignore = options.EffectiveIgnore();
  const std::vector<int> g_table = ValueTable<G>(n, ignore, true);
  const std::vector<int> p_table = ValueTable<P>(n, ignore, false);
  std::vector<int64_t> cells(static_cast<size_t>(n) * (n + 1), 0);
  int64_t ignored = 0;
  const int* const g_lut = g_table.data();
  const int* const p_lut = p_table.data();
  int64_t* const cell = cells.data();
  const int stride = n + 1;
  int bad_r = -1, bad_c = -1;
  for (int r = 0; r < gt.rows && bad_r < 0; ++r) {
    const G* g_row = gt.ptr<G>(r);
    const P* p_row = pred.ptr<P>(r);
    for (int c = 0; c < gt.cols; ++c) {
      const int row = g_lut[g_row[c]];
      if (row == -1) {
        ++ignored;
        continue;
      }
      const int column = p_lut[p_row[c]];
      if ((row | column) < 0) {  // either invalid: report after the loop
        bad_r = r;
        bad_c = c;
        break;
      }
      ++cell[row * stride + column];
    }
  }
  if (bad_r >= 0) {
    const int g = gt.at<G>(bad_r, bad_c), p = pred.at<P>(bad_r, bad_c);
    std::ostringstream s;
    if (g_lut[g] < 0) {
      s << "ground truth has value " << g << " at pixel (x=" << bad_c << ", y=" << bad_r
        << "), outside the class range 0.." << n - 1 << " and not the ignore value " << ignore
        << "; check --num_classes / --ignore";
    } else {
      s << "prediction has value " << p << " at pixel (x=" << bad_c << ", y=" << bad_r
        << "), outside the class range 0.." << n - 1 << " (no information = " << n
        << ", ignore = " << ignore << "); check --num_classes / --ignore";
    }
    return Status::Error(s.str());
  }
  counts->ignored = ignored;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const int64_t k = cells[static_cast<size_t>(i) * (n + 1) + j];
      if (k == 0) continue;
      if (j == n) {
        counts->unpredicted += k;
        if (options.skip_unpredicted) continue;
      }
      counts->pixels += k;
      if (i == j) counts->correct += k;
      local->Add(i, j, k);
    }
  }
  return Status::Ok();
}

}  // namespace

StatusOr<PairCounts> AccumulateConfusion(const cv::Mat& gt, const cv::Mat& pred,
                                         const ConfusionOptions& options, ConfusionMatrix* matrix) {
  CHECK(matrix != nullptr);
  CHECK_EQ(matrix->num_classes(), options.num_classes);
  const int n = options.num_classes;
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
  // Validate and count into a local matrix so that an error leaves `matrix` untouched.
  ConfusionMatrix local(n);
  PairCounts counts;
  Status status;
  if (gt.depth() == CV_8U && pred.depth() == CV_8U) {
    status = CountPair<uint8_t, uint8_t>(gt, pred, options, &local, &counts);
  } else if (gt.depth() == CV_8U) {
    status = CountPair<uint8_t, uint16_t>(gt, pred, options, &local, &counts);
  } else if (pred.depth() == CV_8U) {
    status = CountPair<uint16_t, uint8_t>(gt, pred, options, &local, &counts);
  } else {
    status = CountPair<uint16_t, uint16_t>(gt, pred, options, &local, &counts);
  }
  ROUGHLABEL_RETURN_IF_ERROR(status);
  matrix->Merge(local);
  return counts;
}

Status ConfusionOptions::Check() const {
  ROUGHLABEL_CHECK_FIELD(num_classes >= 1 && num_classes <= 65535, "num_classes", "in 1..65535",
                         num_classes);
  ROUGHLABEL_CHECK_FIELD(ignore_value >= -1, "ignore_value", ">= 0 (or -1 for num_classes)",
                         ignore_value);
  return Status::Ok();
}

}  // namespace roughlabel::evaluation
