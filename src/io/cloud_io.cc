#include "roughlabel/io/cloud_io.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "cloud_header.h"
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

// Reads the x, y, z fields of a PCLPointCloud2 (FLOAT32 or FLOAT64).
StatusOr<std::vector<Eigen::Vector3d>> FromCloud2(const pcl::PCLPointCloud2& c,
                                                  const std::string& path) {
  int offset[3] = {-1, -1, -1};
  uint8_t type[3] = {0, 0, 0};
  const char* names[3] = {"x", "y", "z"};
  for (const pcl::PCLPointField& f : c.fields) {
    for (int k = 0; k < 3; ++k) {
      if (f.name == names[k]) {
        offset[k] = static_cast<int>(f.offset);
        type[k] = f.datatype;
      }
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (offset[k] < 0) {
      return Status::Error(path + ": no '" + names[k] + "' field (need x, y, z)");
    }
    if (type[k] != pcl::PCLPointField::FLOAT32 && type[k] != pcl::PCLPointField::FLOAT64) {
      return Status::Error(path + ": field '" + names[k] +
                           "' is not float or double; convert the cloud to float x y z");
    }
    const size_t bytes = type[k] == pcl::PCLPointField::FLOAT32 ? 4 : 8;
    if (static_cast<size_t>(offset[k]) + bytes > c.point_step) {
      return Status::Error(path + ": field '" + names[k] + "' lies outside the point (offset " +
                           std::to_string(offset[k]) + ", point size " +
                           std::to_string(c.point_step) + "; corrupt header?)");
    }
  }
  const size_t n = static_cast<size_t>(c.width) * c.height;
  if (c.point_step == 0 || c.data.size() / c.point_step < n) {
    return Status::Error(path + ": the data holds fewer points than the header's " +
                         std::to_string(n) + " (truncated file?)");
  }
  std::vector<Eigen::Vector3d> points(n);
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* base = c.data.data() + i * c.point_step;
    for (int k = 0; k < 3; ++k) {
      if (type[k] == pcl::PCLPointField::FLOAT32) {
        float v;
        std::memcpy(&v, base + offset[k], sizeof v);
        points[i][k] = v;
      } else {
        double v;
        std::memcpy(&v, base + offset[k], sizeof v);
        points[i][k] = v;
      }
    }
  }
  // NaN / inf coordinates mark invalid points in PCD and PLY (e.g. an organized depth cloud).
  points.erase(std::remove_if(points.begin(), points.end(),
                              [](const Eigen::Vector3d& p) { return !p.allFinite(); }),
               points.end());
  return points;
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

// PCL throws on some garbage and allocates what a header claims: the header is checked
// first (cloud_header.h) and every exception becomes an error.
StatusOr<std::vector<Eigen::Vector3d>> ReadPclFile(const std::string& path, const std::string& ext,
                                                   const std::string& bytes) {
  const Status invalid = Status::Error("cannot read " + path + " (not a valid " + ext + " file)");
  pcl::PCLPointCloud2 cloud;
  try {
    if (ext == ".pcd") {
      ROUGHLABEL_RETURN_IF_ERROR(internal::CheckPcdHeader(bytes, path));
      pcl::PCDReader reader;
      Eigen::Vector4f origin;
      Eigen::Quaternionf orientation;
      int version = 0, data_type = 0;
      unsigned int data_index = 0;
      if (reader.readHeader(path, cloud, origin, orientation, version, data_type, data_index) < 0 ||
          cloud.fields.empty()) {
        return invalid;
      }
      ROUGHLABEL_ASSIGN_OR_RETURN(std::vector<Eigen::Vector3d> none, FromCloud2(cloud, path));
      if (static_cast<size_t>(cloud.width) * cloud.height == 0) return none;
      if (reader.read(path, cloud) < 0) return invalid;
    } else {
      if (bytes.compare(0, 3, "ply") != 0) return invalid;
      ROUGHLABEL_RETURN_IF_ERROR(internal::CheckPlyHeader(bytes, path));
      if (pcl::io::loadPLYFile(path, cloud) < 0) return invalid;
    }
  } catch (const std::exception& e) {
    return Status::Error("cannot read " + path + " (not a valid " + ext + " file: " + e.what() +
                         ")");
  }
  return FromCloud2(cloud, path);
}

StatusOr<std::vector<Eigen::Vector3d>> ReadPointCloudFile(const std::string& path) {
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
  if (IsTextExtension(ext)) return ParseXyzText(bytes, path);
  return ReadPclFile(path, ext, bytes);
}

}  // namespace

StatusOr<std::vector<Eigen::Vector3d>> ParseXyzText(const std::string& text,
                                                    const std::string& source_name) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(text.size() / 24);
  size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    ++line_no;
    const char* p = text.data() + pos;
    const char* e = text.data() + end;
    pos = end + 1;
    while (p < e && IsSeparator(*p)) ++p;
    if (p == e || *p == '#' || (e - p >= 2 && p[0] == '/' && p[1] == '/')) continue;
    const std::string line(p, e);
    const char* s = line.c_str();
    Eigen::Vector3d xyz;
    for (int k = 0; k < 3; ++k) {
      while (*s && IsSeparator(*s)) ++s;
      char* next = nullptr;
      xyz[k] = std::strtod(s, &next);
      if (next == s || (*next && !IsSeparator(*next)) || !std::isfinite(xyz[k])) {
        std::string shown = line.substr(0, 60);
        while (!shown.empty() && shown.back() == '\r') shown.pop_back();
        return Status::Error(source_name + ":" + std::to_string(line_no) +
                             ": expected three finite numbers 'x y z' but got '" + shown +
                             "' (comment lines start with # or //)");
      }
      s = next;
    }
    points.push_back(xyz);
  }
  return points;
}

StatusOr<std::vector<Eigen::Vector3d>> ReadPointCloud(const std::string& path) {
  ROUGHLABEL_ASSIGN_OR_RETURN(std::vector<Eigen::Vector3d> points, ReadPointCloudFile(path));
  if (points.empty()) {
    return Status::Error("point cloud " + path +
                         " has no points (with finite x, y, z); nothing to compute");
  }
  return points;
}

Status WriteRoughnessCloud(const std::string& path, const std::vector<Eigen::Vector3d>& points,
                           const std::vector<double>& values) {
  if (points.size() != values.size()) {
    return Status::Error("internal: " + std::to_string(points.size()) + " points but " +
                         std::to_string(values.size()) + " values for " + path);
  }
  const std::string ext = Extension(path);
  std::string out;
  out.reserve(points.size() * 48 + 256);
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
  for (size_t i = 0; i < points.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      AppendNumber(&out, points[i][k]);
      out += ' ';
    }
    AppendNumber(&out, values[i]);
    out += '\n';
  }
  return WriteFileAtomic(path, out);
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
