#include "roughlabel/io/label_layout.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>

#include "roughlabel/io/files.h"

namespace roughlabel::io {
namespace {

// frames.csv's columns, in the order they are written.
constexpr const char* kColumns[] = {"index",       "stamp",          "corrected_stamp",
                                    "start_index", "mean_speed_mps", "labeled_pixels",
                                    "reason",      "p2p_pixels",     "p2p_note"};
constexpr int kRequiredColumns = 7;  // the p2p pair is written only with --p2p
enum Column { kIndex, kStamp, kCorrected, kStart, kSpeed, kLabeled, kReason, kP2PPixels, kP2PNote };

std::string Num(double v, const char* fmt) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

std::string Trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

// An integer field; empty gives `if_empty`.
bool ParseInt(const std::string& s, int64_t if_empty, int64_t* out) {
  const std::string t = Trim(s);
  if (t.empty()) {
    *out = if_empty;
    return true;
  }
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return false;
  *out = v;
  return true;
}

// A number field; empty (or nan) gives NaN; inf and out-of-range numbers are refused.
bool ParseDouble(const std::string& s, double* out) {
  const std::string t = Trim(s);
  if (t.empty() || t == "nan" || t == "-nan") {
    *out = std::nan("");
    return true;
  }
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (*end != '\0' || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

// Column positions by name; -1 for an absent optional column.
StatusOr<std::vector<int>> FindColumns(const std::string& header_line, const std::string& source) {
  const std::vector<std::string> header = SplitCsvLine(header_line);
  std::map<std::string, int> by_name;
  for (size_t k = 0; k < header.size(); ++k) by_name.emplace(Trim(header[k]), static_cast<int>(k));
  std::vector<int> cols;
  for (const char* name : kColumns) {
    const auto it = by_name.find(name);
    cols.push_back(it == by_name.end() ? -1 : it->second);
  }
  for (int c = 0; c < kRequiredColumns; ++c) {
    if (cols[c] >= 0) continue;
    return Status::Error(source + ": no `" + kColumns[c] + "` column in the header '" +
                         header_line + "'; expected the frames.csv written by `roughlabel label`");
  }
  if ((cols[kP2PPixels] < 0) != (cols[kP2PNote] < 0)) {
    return Status::Error(source + ": has only one of the columns p2p_pixels, p2p_note");
  }
  return cols;
}

StatusOr<FrameRow> ParseRow(const std::vector<std::string>& f, const std::vector<int>& cols,
                            const std::string& where) {
  auto field = [&](Column c) -> std::string {
    const int k = cols[c];
    return k >= 0 && k < static_cast<int>(f.size()) ? f[k] : std::string();
  };
  auto bad = [&](Column c, const char* what) {
    return Status::Error(where + ": " + kColumns[c] + " '" + field(c) + "' is not " + what);
  };
  FrameRow r;
  if (Trim(field(kIndex)).empty() || !ParseInt(field(kIndex), -1, &r.index) || r.index < 0) {
    return bad(kIndex, "a non-negative integer");
  }
  if (!ParseDouble(field(kStamp), &r.stamp_s)) return bad(kStamp, "a number");
  if (!ParseDouble(field(kCorrected), &r.corrected_stamp_s)) {
    return bad(kCorrected, "a number");
  }
  if (!ParseInt(field(kStart), -1, &r.start_index) || r.start_index < -1) {
    return bad(kStart, "empty or a non-negative integer");
  }
  if (!ParseDouble(field(kSpeed), &r.mean_speed_mps)) return bad(kSpeed, "a number");
  if (!ParseInt(field(kLabeled), 0, &r.labeled_pixels) || r.labeled_pixels < 0) {
    return bad(kLabeled, "a non-negative integer");
  }
  r.reason = Trim(field(kReason));
  if (cols[kP2PPixels] >= 0) {
    if (!ParseInt(field(kP2PPixels), -1, &r.p2p_pixels) || r.p2p_pixels < -2) {
      return bad(kP2PPixels, "empty, -2 or a non-negative integer");
    }
    r.p2p_note = Trim(field(kP2PNote));
  }
  return r;
}

}  // namespace

OutputLayout LabelDirLayout() {
  OutputLayout layout;
  for (const char* file : {kFramesCsv, kPathCsv, kMetricCsv, kManifestJson}) layout.File(file);
  for (const char* plot : {kImuSignalPlot, kPathPlot}) {
    layout.File(std::string(kPlotsDir) + "/" + plot);
  }
  layout.FrameFiles(kImagesDir, ".png")
      .FrameFiles(kLabelsImuDir, ".png")
      .FrameFiles(kLabelsImuValueDir, ".tiff")
      .FrameFiles(kVelocityMaskDir, ".tiff")
      .FrameFiles(kLabelsTimeDir, ".tiff")
      .FrameFiles(kLabelsP2PDir, ".png")
      .FrameFiles(kP2PDistanceDir, ".tiff")
      .FrameFiles(kOverlaysDir, ".jpg")
      .FrameFiles(kOverlaysDir, ".png")
      .FrameFiles(kOverlaysP2PDir, ".jpg")
      .FrameFiles(kOverlaysP2PDir, ".png")
      .Link(kImagesDir);  // with --frames: images -> the frames folder's images
  return layout;
}

std::string FrameStem(int64_t index) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06lld", static_cast<long long>(index));
  return buf;
}

std::string FrameFileName(int64_t index, const std::string& extension) {
  return FrameStem(index) + extension;
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t k = 0; k < line.size(); ++k) {
    const char ch = line[k];
    if (quoted) {
      if (ch == '"' && k + 1 < line.size() && line[k + 1] == '"') {
        fields.back() += '"';
        ++k;
      } else if (ch == '"') {
        quoted = false;
      } else {
        fields.back() += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      fields.emplace_back();
    } else if (ch != '\r') {
      fields.back() += ch;
    }
  }
  return fields;
}

std::string FormatFramesCsv(const std::vector<FrameRow>& rows, bool with_p2p) {
  std::ostringstream out;
  const int columns = with_p2p ? kP2PNote + 1 : kRequiredColumns;
  for (int c = 0; c < columns; ++c) out << (c > 0 ? "," : "") << kColumns[c];
  out << "\n";
  for (const FrameRow& r : rows) {
    out << r.index << ',' << Num(r.stamp_s, "%.9f") << ',' << Num(r.corrected_stamp_s, "%.9f")
        << ',' << (r.start_index >= 0 ? std::to_string(r.start_index) : "") << ','
        << Num(r.mean_speed_mps, "%.6f") << ',' << r.labeled_pixels << ',' << r.reason;
    if (with_p2p) {
      out << ',' << (r.p2p_pixels >= 0 ? std::to_string(r.p2p_pixels) : "") << ',' << r.p2p_note;
    }
    out << "\n";
  }
  return out.str();
}

StatusOr<FramesTable> ParseFramesCsv(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!Trim(line).empty()) break;
  }
  if (Trim(line).empty()) return Status::Error(source + ": empty file, expected a header line");
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::vector<int> cols, FindColumns(line, source));
  FramesTable table;
  table.has_p2p = cols[kP2PPixels] >= 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (Trim(line).empty()) continue;
    ROUGHLABEL_ASSIGN_OR_RETURN(
        FrameRow row,
        ParseRow(SplitCsvLine(line), cols, source + " line " + std::to_string(line_number)));
    table.rows.push_back(std::move(row));
  }
  return table;
}

Status WriteFramesCsv(const LabelLayout& layout, const std::vector<FrameRow>& rows, bool with_p2p) {
  return WriteFileAtomic(layout.Path(kFramesCsv), FormatFramesCsv(rows, with_p2p));
}

StatusOr<FramesTable> ReadFramesCsv(const LabelLayout& layout) {
  const std::string path = layout.Path(kFramesCsv);
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::string text, ReadFile(path));
  return ParseFramesCsv(text, path);
}

}  // namespace roughlabel::io
