#include "roughlabel/labeling/frame_labeler.h"

#include "roughlabel/core/options_check.h"

namespace roughlabel::labeling {

Status FrameLabelerOptions::Check() const {
  ROUGHLABEL_RETURN_IF_ERROR(InField("projection", projection.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(InField("labeler", labeler.Check()));
  ROUGHLABEL_CHECK_FIELD(InRange(min_speed_mps, 0.0, 100.0), "min_speed_mps", "in [0, 100] m/s",
                         min_speed_mps);
  if (labeler.footprint == Footprint::kMetric && !(projection.track_half_width_m > 0.0)) {
    return Status::Error(
        "the metric footprint needs the vehicle's width: `projection.track_half_width_m` > 0");
  }
  return Status::Ok();
}

FrameLabel LabelFrame(const Path& path, const std::vector<double>& metric,
                      const std::vector<double>& speed_mps, int start_index,
                      const Eigen::Isometry3d& cam_from_robot, const PinholeCamera& camera,
                      const FrameLabelerOptions& options) {
  FrameLabel out;
  if (start_index < 0) {
    out.reason = kReasonNoImu;
    return out;
  }
  out.projected = ProjectPath(path, start_index, cam_from_robot, camera, options.projection);
  if (out.projected.empty()) {
    // Standing still, the path ahead is the robot's own footprint, under the camera.
    out.reason =
        speed_mps[start_index] < options.min_speed_mps ? kReasonRobotStopped : kReasonPathNotInView;
    return out;
  }
  std::vector<LabelPoint> points;
  points.reserve(out.projected.size());
  for (const ProjectedPathPoint& p : out.projected) {
    // Time after the frame's own sample on the path (the IMU clock's origin is far from 0).
    points.push_back({p.u, p.v, metric[p.path_index], p.z_cam, p.half_width_px,
                      path[p.path_index].t_s - path[start_index].t_s});
  }
  LabelerOptions labeler = options.labeler;
  labeler.width = camera.width;
  labeler.height = camera.height;
  out.labels = LabelRows(points, labeler);
  double speed_sum = 0.0;
  for (int i : out.labels.used_points) speed_sum += speed_mps[out.projected[i].path_index];
  out.mean_speed_mps =
      out.labels.used_points.empty() ? 0.0 : speed_sum / out.labels.used_points.size();
  out.labeled_pixels = out.labels.labeled_pixels;
  if (out.labeled_pixels == 0) {
    out.reason = kReasonPathAboveLabelRows;
  } else if (out.mean_speed_mps < options.min_speed_mps) {
    out.reason = kReasonRobotStopped;
  }
  return out;
}

}  // namespace roughlabel::labeling
