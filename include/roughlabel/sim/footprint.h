// Footprint truth (issue 20): where every label-row pixel's seen ground point lies relative to
// the path the robot drove. The driven centreline is the polyline of the robot origin's true
// planar positions (truth/trajectory.csv); a pixel's footprint distance is the ground-plane
// (x, y) distance from the point it sees to the nearest point of that polyline, its range the
// seen point's camera-frame z. Pure: no files.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <unordered_map>
#include <vector>

#include "roughlabel/core/camera.h"

namespace roughlabel::sim {

// Distance in the ground plane from (x, y) to a polyline. The vertices are first thinned to
// ones at least `min_spacing_m` apart (the 200 Hz truth path has 5 cm segments; on a curve of
// radius 25 m a 0.25 m chord leaves the arc by 0.3 mm). Queries are exact for the thinned
// polyline: each grid cell (cell_m a side) caches, on first use, the segments within
// D(centre) + cell diagonal of its centre, which contain the nearest segment of every point of
// the cell. Beyond max_distance_m the distance is +inf. Not thread-safe (the cache).
class CentrelineDistance {
 public:
  // `points`: the polyline's vertices in order (at least one). All lengths > 0.
  explicit CentrelineDistance(const std::vector<Eigen::Vector2d>& points, double cell_m = 0.25,
                              double max_distance_m = 5.0, double min_spacing_m = 0.25);
  // Distance from (x, y) to the nearest point of the polyline, metres; +inf beyond
  // max_distance_m.
  double Distance(double x_m, double y_m);
  int num_vertices() const { return static_cast<int>(points_.size()); }

 private:
  const std::vector<int>& Candidates(int64_t ix, int64_t iy);
  std::vector<Eigen::Vector2d> points_;
  double cell_m_, max_distance_m_;
  std::unordered_map<uint64_t, std::vector<int>> cells_;  // segment i = points i..i+1
};

// Distance from p to the segment a-b (a point when a == b), metres.
double PointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b);

// Values stored in the footprint files are rounded to multiples of this (2^-10 m, ~1 mm): the
// low mantissa bits are then zero and the float TIFFs deflate ~2x smaller.
constexpr double kFootprintQuantumM = 1.0 / 1024.0;

struct FootprintImages {
  cv::Mat distance_m;  // CV_32FC1: footprint distance, NaN outside the label rows and for sky
  cv::Mat range_m;     // CV_32FC1: camera-frame z of the seen point, NaN likewise
};

// For the bottom `label_rows` rows of `true_depth` (noise-free z, NaN = sky): back-projects
// each pixel with K, maps it to the world with world_from_cam and measures its distance to the
// centreline. Values rounded to kFootprintQuantumM. Rows are split between
// `centrelines->size()` workers, each with its own copy (cache); the values do not depend on it.
FootprintImages FootprintTruth(const cv::Mat& true_depth, const PinholeCamera& K,
                               const Eigen::Isometry3d& world_from_cam, int label_rows,
                               std::vector<CentrelineDistance>* centrelines);

}  // namespace roughlabel::sim
