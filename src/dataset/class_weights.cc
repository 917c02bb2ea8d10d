#include "roughlabel/dataset/class_weights.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace roughlabel::dataset {

Status AddLabelImage(const cv::Mat& labels, int ignore_value, ClassFrequencies* f) {
  CHECK(f != nullptr);
  const int n = f->num_classes;
  if (labels.empty() || labels.channels() != 1 ||
      (labels.depth() != CV_8U && labels.depth() != CV_16U)) {
    return Status::Error("expected a non-empty single-channel 8- or 16-bit class image");
  }
  std::vector<int64_t> counts(n, 0);
  for (int r = 0; r < labels.rows; ++r) {
    for (int c = 0; c < labels.cols; ++c) {
      const int v = labels.depth() == CV_8U ? labels.at<uint8_t>(r, c) : labels.at<uint16_t>(r, c);
      if (v == ignore_value || v == n) continue;
      if (v > n) {
        std::ostringstream s;
        s << "label value " << v << " at pixel (x=" << c << ", y=" << r
          << ") is outside the class range 0.." << n - 1 << " (no information = " << n
          << ", ignore = " << ignore_value << "); check --num_classes / --ignore";
        return Status::Error(s.str());
      }
      ++counts[v];
    }
  }
  const int64_t size = static_cast<int64_t>(labels.rows) * labels.cols;
  for (int c = 0; c < n; ++c) {
    if (counts[c] == 0) continue;
    f->class_pixels[c] += counts[c];
    f->image_pixels[c] += size;
    ++f->images[c];
  }
  ++f->total_images;
  return Status::Ok();
}

ClassWeights MedianFrequencyWeights(const ClassFrequencies& f) {
  ClassWeights w;
  const int n = f.num_classes;
  w.frequency.assign(n, 0.0);
  w.present.assign(n, false);
  w.weight.assign(n, 0.0);
  std::vector<double> present;
  for (int c = 0; c < n; ++c) {
    if (f.class_pixels[c] == 0) continue;
    w.present[c] = true;
    w.frequency[c] =
        static_cast<double>(f.class_pixels[c]) / static_cast<double>(f.image_pixels[c]);
    present.push_back(w.frequency[c]);
  }
  if (present.empty()) return w;
  std::sort(present.begin(), present.end());
  const size_t m = present.size();
  w.median_frequency = m % 2 == 1 ? present[m / 2] : 0.5 * (present[m / 2 - 1] + present[m / 2]);
  for (int c = 0; c < n; ++c) {
    if (w.present[c]) w.weight[c] = w.median_frequency / w.frequency[c];  // eq. 5.3
  }
  return w;
}

std::string CaffeLossParam(const ClassWeights& weights, int ignore_label) {
  std::ostringstream out;
  out << "loss_param {\n  weight_by_label_freqs: true\n  ignore_label: " << ignore_label << "\n";
  char buf[64];
  for (size_t c = 0; c < weights.weight.size(); ++c) {
    std::snprintf(buf, sizeof(buf), "%.6f", weights.weight[c]);
    out << "  class_weighting: " << buf << "  # class " << c << "\n";
  }
  out << "}\n";
  return out.str();
}

}  // namespace roughlabel::dataset
