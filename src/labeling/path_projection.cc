#include "roughlabel/labeling/path_projection.h"

#include <cmath>

#include "roughlabel/core/options_check.h"

namespace roughlabel::labeling {

StatusOr<PathClip> ParsePathClip(const std::string& name) {
  if (name == "first_exit") return PathClip::kFirstExit;
  if (name == "thesis") return PathClip::kThesis;
  return Status::Error("unknown --path_clip '" + name + "': use first_exit or thesis");
}

std::string PathClipName(PathClip clip) {
  return clip == PathClip::kFirstExit ? "first_exit" : "thesis";
}

Eigen::Vector3d GroundPointInRobotFrame(const Path& path, int start, int j, double path_height_m) {
  const PathSample& s = path[start];
  const PathSample& p = path[j];
  const double c = std::cos(s.theta_rad), sn = std::sin(s.theta_rad);
  const double dx = p.x_m - s.x_m, dy = p.y_m - s.y_m;
  return Eigen::Vector3d(c * dx + sn * dy, -sn * dx + c * dy, -path_height_m);
}

Eigen::Vector3d LateralGroundPointInRobotFrame(const Path& path, int start, int j,
                                               double path_height_m, double lateral_m) {
  const double heading = path[j].theta_rad - path[start].theta_rad;
  return GroundPointInRobotFrame(path, start, j, path_height_m) +
         lateral_m * Eigen::Vector3d(-std::sin(heading), std::cos(heading), 0.0);
}

namespace {

// Half the pixel width between the track edges of sample j (see ProjectedPathPoint).
double TrackHalfWidthPx(const Path& path, int start, int j, const Eigen::Isometry3d& cam_from_robot,
                        const PinholeCamera& camera, const ProjectionOptions& o, double u) {
  const auto edge = [&](double side) {
    return geometry::ProjectRobotPoint(
        camera, cam_from_robot,
        LateralGroundPointInRobotFrame(path, start, j, o.path_height_m,
                                       side * o.track_half_width_m));
  };
  const auto left = edge(1.0), right = edge(-1.0);
  if (left && right) return 0.5 * std::fabs(left->u - right->u);
  if (left) return std::fabs(left->u - u);
  if (right) return std::fabs(right->u - u);
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

std::vector<ProjectedPathPoint> ProjectPath(const Path& path, int start_index,
                                            const Eigen::Isometry3d& cam_from_robot,
                                            const PinholeCamera& camera,
                                            const ProjectionOptions& options) {
  std::vector<ProjectedPathPoint> out;
  if (start_index < 0 || start_index >= static_cast<int>(path.size())) return out;
  const double t_end = options.max_lookahead_s > 0.0
                           ? path[start_index].t_s + options.max_lookahead_s
                           : std::numeric_limits<double>::infinity();
  bool entered = false;
  for (int j = start_index; j < static_cast<int>(path.size()); ++j) {
    if (path[j].t_s > t_end) break;
    const Eigen::Vector3d x = GroundPointInRobotFrame(path, start_index, j, options.path_height_m);
    const auto px = geometry::ProjectRobotPoint(camera, cam_from_robot, x);
    const bool inside =
        px.has_value() && geometry::InImage(px->u, px->v, camera.width, camera.height);
    if (inside) {
      entered = true;
      out.push_back({j, px->u, px->v, px->z_cam});
      if (options.track_half_width_m > 0.0) {
        out.back().half_width_px =
            TrackHalfWidthPx(path, start_index, j, cam_from_robot, camera, options, px->u);
      }
    } else if (entered && options.clip == PathClip::kFirstExit) {
      break;
    }
  }
  return out;
}

Status ProjectionOptions::Check() const {
  ROUGHLABEL_CHECK_FIELD(std::isfinite(path_height_m), "path_height_m", "finite", path_height_m);
  ROUGHLABEL_CHECK_FIELD(InRange(max_lookahead_s, 0.0, 86400.0), "max_lookahead_s",
                         "in [0, 86400] s (0 = all)", max_lookahead_s);
  ROUGHLABEL_CHECK_FIELD(InRange(track_half_width_m, 0.0, 5.0), "track_half_width_m",
                         "in [0, 5] m (0 = not computed)", track_half_width_m);
  return Status::Ok();
}

}  // namespace roughlabel::labeling
