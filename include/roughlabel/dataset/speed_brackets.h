// Speed brackets for the per-speed ensemble (thesis §5.4.2.3): 0–10, 10–20, 20–30, 30–40 km/h
// by default, 5 km/h wide with `--bracket_kmh=5`. km/h only in names (SPEC §1).
#pragma once

#include <string>
#include <vector>

#include "roughlabel/core/status.h"

namespace roughlabel::dataset {

struct SpeedBracketOptions {
  double width_kmh = 10.0;
  double max_kmh = 40.0;

  // Both finite and > 0.
  Status Check() const;
};

struct SpeedBracket {
  double low_kmh = 0.0;   // inclusive
  double high_kmh = 0.0;  // exclusive, except the last bracket which takes every faster frame
  std::string name;       // "00-10kmh", "35-40kmh"
};

std::vector<SpeedBracket> MakeSpeedBrackets(const SpeedBracketOptions& options);

// Bracket of a mean speed in m/s: |v| * 3.6 km/h (a reversing frame is bracketed by its
// magnitude); speeds at or above max_kmh go into the last bracket; -1 for NaN/inf.
int SpeedBracketIndex(double speed_mps, const SpeedBracketOptions& options);

}  // namespace roughlabel::dataset
