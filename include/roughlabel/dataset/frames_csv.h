// Parsing the `frames.csv` written by `roughlabel label` (SPEC §10). Pure: text in, records
// out (the pipeline reads the file). Columns are found by header name, case-insensitively:
//  - index:  a column named `index` (or `frame`, `frame_index`), required;
//  - speed:  the first column whose name contains `speed`, preferring one that also contains
//            `mean`; optional (NaN when missing or empty, `nan` accepted);
//  - labeled pixels: the first column containing `labeled` or `labelled`; optional (-1);
//  - reason: the first column containing `reason`; optional.
// Fields may be double-quoted (RFC 4180, "" inside quotes); blank lines are skipped.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "roughlabel/core/status.h"

namespace roughlabel::dataset {

struct FrameRecord {
  int64_t index = 0;
  double mean_speed_mps = 0.0;  // NaN when unknown
  int64_t labeled_pixels = -1;  // -1 when the file has no such column
  std::string reason;           // why the frame got no label, empty otherwise
};

struct FramesTable {
  std::vector<FrameRecord> frames;  // file order
  bool has_speed = false;
  std::string speed_column;  // header name used for the speed
};

// `source` names the file in errors ("frames.csv line 7: ...").
StatusOr<FramesTable> ParseFramesCsv(const std::string& text, const std::string& source);

// Splits one CSV line into fields (quotes handled).
std::vector<std::string> SplitCsvLine(const std::string& line);

}  // namespace roughlabel::dataset
