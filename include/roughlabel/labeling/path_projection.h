// Projecting the driven path into an image (SPEC §5; thesis §4.2, eq. 4.4-4.5). Pure.
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <string>
#include <vector>

#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"
#include "roughlabel/geometry/camera_projection.h"

namespace roughlabel::labeling {

enum class PathClip {
  kFirstExit,  // stop at the first point that leaves the image after one has entered
  kThesis      // keep every in-image point up to the end of the path (thesis §4.2)
};
StatusOr<PathClip> ParsePathClip(const std::string& name);  // first_exit, thesis
std::string PathClipName(PathClip clip);

struct ProjectionOptions {
  double path_height_m = 2.0;  // height of the robot-frame origin above the ground
  PathClip clip = PathClip::kFirstExit;
  // Only path samples with t <= t[start] + max_lookahead_s are projected (0 = to the end of
  // the path). Bounds the work per frame; 30 s is far beyond the 300 label rows.
  double max_lookahead_s = 30.0;
  // > 0: also project the two wheel-track edges of each kept point, the ground points
  // +-track_half_width_m along the robot's y axis at that point (the metric footprint,
  // issue 20), into ProjectedPathPoint::half_width_px. 0 = not computed (the thesis's rule).
  double track_half_width_m = 0.0;

  // path_height_m finite, max_lookahead_s finite and >= 0, track_half_width_m in [0, 5].
  Status Check() const;
};

struct ProjectedPathPoint {
  int path_index = 0;  // index into the path (and the metric, which shares its samples)
  double u = 0.0;      // pixel column (0-based, centres at integers)
  double v = 0.0;      // pixel row
  double z_cam = 0.0;  // depth in the camera frame, metres
  // With track_half_width_m > 0: |u_left - u_right| / 2 of the track edges' pixels (px), or
  // |u_edge - u| when one edge is behind the camera; NaN when not computed or both are.
  double half_width_px = std::numeric_limits<double>::quiet_NaN();
};

// Ground point of path sample j in the robot frame at sample `start`:
// (R(theta_s)^T (p_j - p_s), -path_height_m).
Eigen::Vector3d GroundPointInRobotFrame(const Path& path, int start, int j, double path_height_m);
// The ground point of sample j moved `lateral_m` along the robot's +y axis at sample j
// (left of the direction of travel), in the robot frame at `start`:
// GroundPointInRobotFrame + lateral_m (-sin(theta_j - theta_s), cos(theta_j - theta_s), 0).
Eigen::Vector3d LateralGroundPointInRobotFrame(const Path& path, int start, int j,
                                               double path_height_m, double lateral_m);

// Path samples j >= start_index as pixels, in path order: x_cam = cam_from_robot * ground
// point, pixel = P x_cam / third row. A point is kept while z_cam > 0 and its pixel lies in
// the camera's width x height image (geometry::InImage); clipping per options.clip.
std::vector<ProjectedPathPoint> ProjectPath(const Path& path, int start_index,
                                            const Eigen::Isometry3d& cam_from_robot,
                                            const PinholeCamera& camera,
                                            const ProjectionOptions& options);

}  // namespace roughlabel::labeling
