#include "roughlabel/io/cloud_io.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "pcd_ply.h"
#include "roughlabel/core/parallel.h"
#include "roughlabel/io/files.h"

namespace roughlabel::io {
namespace {

std::string Extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool IsTextExtension(const std::string& ext) {
  return ext == ".xyz" || ext == ".asc" || ext == ".txt";
}

const char* kFormats = ".xyz, .asc, .txt, .pcd or .ply";

bool IsSeparator(char c) { return c == ' ' || c == '\t' || c == ',' || c == ';' || c == '\r'; }

// One number of a text cloud, starting at s (separators skipped): from_chars, and strtod's
// exact rules (leading '+', hex, any white space) when from_chars does not take the word.
bool ParseNumber(const char*& s, const char* e, double* out) {
  while (s < e && IsSeparator(*s)) ++s;
  const char* b = s;
  if (b < e && *b == '+' && b + 1 < e && b[1] != '-' && b[1] != '+') ++b;
  const auto r = std::from_chars(b, e, *out);
  if (r.ec == std::errc() && r.ptr != b && (r.ptr == e || IsSeparator(*r.ptr))) {
    s = r.ptr;
    return std::isfinite(*out);
  }
  const std::string word(s, e);  // NUL-terminated for strtod
  char* next = nullptr;
  *out = std::strtod(word.c_str(), &next);
  if (next == word.c_str() || (*next && !IsSeparator(*next)) || !std::isfinite(*out)) {
    return false;
  }
  s += next - word.c_str();
  return true;
}

// A piece of a text cloud: its points, its line count, and its first bad line (1-based
// within the piece; 0 = none).
struct XyzPiece {
  std::vector<Eigen::Vector3d> points;
  int lines = 0;
  int error_line = 0;
  std::string bad_line;
};

XyzPiece ParseXyzPiece(const char* begin, const char* end) {
  XyzPiece piece;
  piece.points.reserve(static_cast<size_t>(end - begin) / 24);
  const char* pos = begin;
  while (pos < end) {
    const char* e = static_cast<const char*>(std::memchr(pos, '\n', end - pos));
    if (e == nullptr) e = end;
    ++piece.lines;
    const char* p = pos;
    pos = e + 1;
    while (p < e && IsSeparator(*p)) ++p;
    if (p == e || *p == '#' || (e - p >= 2 && p[0] == '/' && p[1] == '/')) continue;
    Eigen::Vector3d xyz;
    const char* s = p;
    for (int k = 0; k < 3; ++k) {
      if (!ParseNumber(s, e, &xyz[k])) {
        std::string shown(p, std::min<size_t>(e - p, 60));
        while (!shown.empty() && shown.back() == '\r') shown.pop_back();
        piece.error_line = piece.lines;
        piece.bad_line = shown;
        return piece;
      }
    }
    piece.points.push_back(xyz);
  }
  return piece;
}

void AppendNumber(std::string* out, double v) {
  if (std::isnan(v)) {
    *out += "nan";
    return;
  }
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  out->append(buf, res.ptr);
}

// Our own readers (pcd_ply.h): the header is checked first (cloud_header.h), nothing is
// allocated that the file's size does not back.
StatusOr<std::vector<Eigen::Vector3d>> ReadPcdOrPly(const std::string& path, const std::string& ext,
                                                    const std::string& bytes) {
  if (ext == ".pcd") return internal::ReadPcd(bytes, path);
  if (bytes.compare(0, 3, "ply") != 0) {
    return Status::Error("cannot read " + path + " (not a valid " + ext + " file)");
  }
  return internal::ReadPly(bytes, path);
}

StatusOr<std::vector<Eigen::Vector3d>> ReadPointCloudFile(const std::string& path,
                                                          int num_threads) {
  const std::string ext = Extension(path);
  if (!IsTextExtension(ext) && ext != ".pcd" && ext != ".ply") {
    return Status::Error("unknown point cloud extension '" + ext + "' of " + path + ": use " +
                         kFormats);
  }
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return Status::Error("point cloud " + path + " does not exist");
  if (!S_ISREG(st.st_mode)) {
    return Status::Error("point cloud " + path + " is not a regular file (a directory?)");
  }
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::string bytes, ReadFile(path));
  if (IsTextExtension(ext)) return ParseXyzText(bytes, path, num_threads);
  return ReadPcdOrPly(path, ext, bytes);
}

}  // namespace

StatusOr<std::vector<Eigen::Vector3d>> ParseXyzText(const std::string& text,
                                                    const std::string& source_name,
                                                    int num_threads) {
  // Pieces of at least 1 MiB, cut after a newline, parsed in parallel and joined in order.
  constexpr size_t kMinPiece = size_t{1} << 20;
  const int pieces = ParallelWorkers(text.size() / kMinPiece + 1, num_threads, 1);
  std::vector<size_t> cut = {0};
  for (int k = 1; k < pieces; ++k) {
    const size_t at = std::max(cut.back(), text.size() * k / pieces);
    const size_t nl = text.find('\n', at);
    cut.push_back(nl == std::string::npos ? text.size() : nl + 1);
  }
  cut.push_back(text.size());
  std::vector<XyzPiece> parsed(pieces);
  ParallelFor(pieces, pieces, 1, [&](int, size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k) {
      parsed[k] = ParseXyzPiece(text.data() + cut[k], text.data() + cut[k + 1]);
    }
  });
  int lines_before = 0;
  size_t total = 0;
  for (const XyzPiece& piece : parsed) {
    if (!piece.bad_line.empty() || piece.error_line > 0) {
      return Status::Error(source_name + ":" + std::to_string(lines_before + piece.error_line) +
                           ": expected three finite numbers 'x y z' but got '" + piece.bad_line +
                           "' (comment lines start with # or //)");
    }
    lines_before += piece.lines;
    total += piece.points.size();
  }
  if (parsed.size() == 1) return std::move(parsed[0].points);
  std::vector<Eigen::Vector3d> points;
  points.reserve(total);
  for (const XyzPiece& piece : parsed) {
    points.insert(points.end(), piece.points.begin(), piece.points.end());
  }
  return points;
}

StatusOr<std::vector<Eigen::Vector3d>> ReadPointCloud(const std::string& path, int num_threads) {
  ROUGHLABEL_ASSIGN_OR_RETURN(std::vector<Eigen::Vector3d> points,
                              ReadPointCloudFile(path, num_threads));
  if (points.empty()) {
    return Status::Error("point cloud " + path +
                         " has no points (with finite x, y, z); nothing to compute");
  }
  return points;
}

Status WriteRoughnessCloud(const std::string& path, const std::vector<Eigen::Vector3d>& points,
                           const std::vector<double>& values, int num_threads) {
  if (points.size() != values.size()) {
    return Status::Error("internal: " + std::to_string(points.size()) + " points but " +
                         std::to_string(values.size()) + " values for " + path);
  }
  const std::string ext = Extension(path);
  std::string out;
  if (ext == ".pcd") {
    const std::string n = std::to_string(points.size());
    out +=
        "# .PCD v0.7 - Point Cloud Data file format (roughlabel roughness)\nVERSION 0.7\n"
        "FIELDS x y z roughness\nSIZE 8 8 8 8\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH " +
        n + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\nDATA ascii\n";
  } else if (!IsTextExtension(ext)) {
    return Status::Error("unknown output extension '" + ext + "' of " + path +
                         ": use .asc, .xyz, .txt or .pcd");
  }
  // Pieces of 16384 points formatted independently and joined in order.
  constexpr size_t kPiece = 16384;
  const size_t pieces = (points.size() + kPiece - 1) / kPiece;
  std::vector<std::string> text(pieces);
  ParallelFor(pieces, num_threads, 1, [&](int, size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k) {
      std::string& piece = text[k];
      const size_t last = std::min(points.size(), (k + 1) * kPiece);
      piece.reserve((last - k * kPiece) * 80);
      for (size_t i = k * kPiece; i < last; ++i) {
        for (int c = 0; c < 3; ++c) {
          AppendNumber(&piece, points[i][c]);
          piece += ' ';
        }
        AppendNumber(&piece, values[i]);
        piece += '\n';
      }
    }
  });
  std::vector<std::string_view> all = {out};
  all.insert(all.end(), text.begin(), text.end());
  return WriteFileAtomic(path, all);
}

Status WriteXyzText(const std::string& path, const std::vector<Eigen::Vector3d>& points) {
  std::string out;
  out.reserve(points.size() * 40);
  for (const Eigen::Vector3d& p : points) {
    for (int k = 0; k < 3; ++k) {
      AppendNumber(&out, p[k]);
      out += k < 2 ? ' ' : '\n';
    }
  }
  return WriteFileAtomic(path, out);
}

}  // namespace roughlabel::io
