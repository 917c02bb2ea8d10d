#include "roughlabel/pipeline/compare_labels.h"

#include <set>

#include "roughlabel/io/files.h"

namespace roughlabel::pipeline {

namespace {

StatusOr<std::vector<std::string>> ListOrEmpty(const std::string& dir) {
  if (!io::FileExists(dir)) return std::vector<std::string>();
  return io::ListFiles(dir, ".png");
}

}  // namespace

StatusOr<LabelAgreement> CompareLabelSets(const std::string& dir_a, const std::string& dir_b,
                                          const std::string& subdir, int no_information) {
  const std::string a = dir_a + "/" + subdir;
  const std::string b = dir_b + "/" + subdir;
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto names_a, ListOrEmpty(a));
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto names_b, ListOrEmpty(b));
  std::set<std::string> names(names_a.begin(), names_a.end());
  names.insert(names_b.begin(), names_b.end());
  LabelAgreement result;
  for (const std::string& name : names) {
    cv::Mat la, lb;
    if (io::FileExists(a + "/" + name)) {
      ROUGHLABEL_ASSIGN_OR_RETURN(la, io::ReadImage(a + "/" + name));
    }
    if (io::FileExists(b + "/" + name)) {
      ROUGHLABEL_ASSIGN_OR_RETURN(lb, io::ReadImage(b + "/" + name));
    }
    const cv::Mat& any = la.empty() ? lb : la;
    if (la.empty()) la = cv::Mat(any.size(), CV_8UC1, cv::Scalar(no_information));
    if (lb.empty()) lb = cv::Mat(any.size(), CV_8UC1, cv::Scalar(no_information));
    if (la.size() != lb.size() || la.type() != CV_8UC1 || lb.type() != CV_8UC1) {
      return Status::Error("label images " + a + "/" + name + " and " + b + "/" + name +
                           " differ in size or are not 8-bit single-channel");
    }
    ++result.frames;
    for (int r = 0; r < la.rows; ++r) {
      const uint8_t* pa = la.ptr<uint8_t>(r);
      const uint8_t* pb = lb.ptr<uint8_t>(r);
      for (int c = 0; c < la.cols; ++c) {
        const bool ka = pa[c] != no_information;
        const bool kb = pb[c] != no_information;
        result.union_pixels += ka || kb;
        result.both_pixels += ka && kb;
        result.equal_pixels += ka && kb && pa[c] == pb[c];
      }
    }
  }
  return result;
}

}  // namespace roughlabel::pipeline
