// Whether a calibration YAML (the output of `roughlabel calibrate`, SPEC §8) may be used:
// its `calibration.verdict` (written by calibrate: "usable", or "failed: <reason>") and the
// `std_devs` that are not finite. A file without these sections (a rig file, a Kalibr
// camchain, an older calibration) has neither.
#pragma once

#include <string>
#include <vector>

#include "roughlabel/core/status.h"

namespace roughlabel::io {

inline constexpr const char* kCalibrationUsable = "usable";

struct CalibrationVerdict {
  std::string verdict;                           // "" when the file has none
  std::vector<std::string> non_finite_std_devs;  // names under `std_devs:` that are NaN / inf
};

// Reads the two sections of `path`; an error only when the file cannot be read or parsed.
StatusOr<CalibrationVerdict> ReadCalibrationVerdict(const std::string& path);

}  // namespace roughlabel::io
