// Agreement of two label sets over the pixels labeled by either (the calibration's acceptance
// measure): a frame present in one set only counts as unlabeled in the other.
#pragma once

#include <string>

#include "roughlabel/core/status.h"

namespace roughlabel::pipeline {

struct LabelAgreement {
  int frames = 0;            // frames labeled in at least one set
  int64_t union_pixels = 0;  // labeled in either set
  int64_t both_pixels = 0;   // labeled in both
  int64_t equal_pixels = 0;  // labeled in both with the same class
  // equal / union; 0 when no pixel is labeled anywhere.
  double agreement() const {
    return union_pixels > 0 ? static_cast<double>(equal_pixels) / union_pixels : 0.0;
  }
};

// Compares `<dir_a>/<subdir>/*.png` with `<dir_b>/<subdir>/*.png` (uint8 classes,
// `no_information` where unlabeled). Errors name the file (unreadable, sizes differ).
StatusOr<LabelAgreement> CompareLabelSets(const std::string& dir_a, const std::string& dir_b,
                                          const std::string& subdir, int no_information);

}  // namespace roughlabel::pipeline
