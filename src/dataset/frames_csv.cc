#include "roughlabel/dataset/frames_csv.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace roughlabel::dataset {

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

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

bool ParseInt(const std::string& s, int64_t* out) {
  const std::string t = Trim(s);
  if (t.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return false;
  *out = v;
  return true;
}

bool ParseDouble(const std::string& s, double* out) {
  const std::string t = Lower(Trim(s));
  if (t.empty() || t == "nan" || t == "-nan") {
    *out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (*end != '\0') return false;
  *out = v;
  return true;
}

}  // namespace

StatusOr<FramesTable> ParseFramesCsv(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_number;
    if (!Trim(line).empty()) {
      header = SplitCsvLine(line);
      break;
    }
  }
  if (header.empty()) return Status::Error(source + ": empty file, expected a header line");
  int index_col = -1, speed_col = -1, labeled_col = -1, reason_col = -1;
  bool speed_has_mean = false;
  for (size_t k = 0; k < header.size(); ++k) {
    const std::string name = Lower(Trim(header[k]));
    const int col = static_cast<int>(k);
    if (index_col < 0 && (name == "index" || name == "frame" || name == "frame_index")) {
      index_col = col;
    }
    if (name.find("speed") != std::string::npos) {
      const bool has_mean = name.find("mean") != std::string::npos;
      if (speed_col < 0 || (has_mean && !speed_has_mean)) {
        speed_col = col;
        speed_has_mean = has_mean;
      }
    }
    if (labeled_col < 0 &&
        (name.find("labeled") != std::string::npos || name.find("labelled") != std::string::npos)) {
      labeled_col = col;
    }
    if (reason_col < 0 && name.find("reason") != std::string::npos) reason_col = col;
  }
  if (index_col < 0) {
    return Status::Error(source + ": no `index` column in the header '" + line +
                         "'; expected the frames.csv written by `roughlabel label`");
  }
  FramesTable table;
  table.has_speed = speed_col >= 0;
  if (speed_col >= 0) table.speed_column = Trim(header[speed_col]);
  while (std::getline(in, line)) {
    ++line_number;
    if (Trim(line).empty()) continue;
    const std::vector<std::string> f = SplitCsvLine(line);
    const std::string where = source + " line " + std::to_string(line_number);
    auto field = [&](int col) -> std::string {
      return col >= 0 && col < static_cast<int>(f.size()) ? f[col] : std::string();
    };
    FrameRecord r;
    if (!ParseInt(field(index_col), &r.index) || r.index < 0) {
      return Status::Error(where + ": index '" + field(index_col) +
                           "' is not a non-negative integer");
    }
    r.mean_speed_mps = std::numeric_limits<double>::quiet_NaN();
    if (speed_col >= 0 && !ParseDouble(field(speed_col), &r.mean_speed_mps)) {
      return Status::Error(where + ": speed '" + field(speed_col) + "' is not a number");
    }
    if (labeled_col >= 0) {
      double v = 0;
      if (!ParseDouble(field(labeled_col), &v)) {
        return Status::Error(where + ": labeled pixels '" + field(labeled_col) +
                             "' is not a number");
      }
      r.labeled_pixels = std::isfinite(v) ? static_cast<int64_t>(v) : 0;
    }
    if (reason_col >= 0) r.reason = Trim(field(reason_col));
    table.frames.push_back(r);
  }
  return table;
}

}  // namespace roughlabel::dataset
