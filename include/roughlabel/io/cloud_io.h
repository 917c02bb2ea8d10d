// Point cloud files for `roughlabel roughness` (SPEC §9).
//  - .xyz / .asc / .txt: one point a line, columns x y z separated by whitespace (or ',' / ';'),
//    extra columns ignored; blank lines and lines starting with '#' or '//' are skipped.
//  - .pcd / .ply: read with PCL (fields x, y, z; float or double).
// Roughness output: .asc / .xyz / .txt lines "x y z value" in input order ("nan" where there is
// no value), or an ASCII .pcd with fields x y z roughness. Written atomically (io/files.h).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "roughlabel/core/status.h"

namespace roughlabel::io {

// Reads the points of a cloud file (by extension, case-insensitive). Errors name the file
// and, for text files, the line number. Refused: a path that is not a regular file, a
// PCD/PLY header that claims more points than the file holds (checked before PCL reads it),
// non-finite numbers in a text cloud, and a cloud without points. PCD/PLY points with a
// NaN/inf coordinate (PCL's "invalid point") are dropped.
StatusOr<std::vector<Eigen::Vector3d>> ReadPointCloud(const std::string& path);

// Parses the text format above; `source_name` is used in error messages.
StatusOr<std::vector<Eigen::Vector3d>> ParseXyzText(const std::string& text,
                                                    const std::string& source_name);

// Writes points with one value each (NaN -> "nan"), by extension: .asc/.xyz/.txt or .pcd.
// Numbers are written in the shortest form that reads back to the same double.
Status WriteRoughnessCloud(const std::string& path, const std::vector<Eigen::Vector3d>& points,
                           const std::vector<double>& values);

// Plain "x y z" lines (e.g. the input of CloudCompare), atomically.
Status WriteXyzText(const std::string& path, const std::vector<Eigen::Vector3d>& points);

}  // namespace roughlabel::io
