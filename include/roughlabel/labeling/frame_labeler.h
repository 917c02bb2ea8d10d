// The label of one camera frame (SPEC §5-6, §10): from the frame's start index on the path,
// project the path ahead, label the rows, take the mean speed over the points used, and say
// why the frame has no label if it has none. Pure: the path and its signals in, images out.
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <string>
#include <vector>

#include "roughlabel/core/camera.h"
#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"
#include "roughlabel/labeling/path_projection.h"
#include "roughlabel/labeling/perspective_labeler.h"

namespace roughlabel::labeling {

// Why a frame gets no label (frames.csv's `reason`; empty when it is labeled).
inline constexpr char kReasonNoImu[] = "no_imu";  // no path sample near the frame's stamp
inline constexpr char kReasonRobotStopped[] = "robot_stopped";
inline constexpr char kReasonPathNotInView[] = "path_not_in_view";
inline constexpr char kReasonPathAboveLabelRows[] = "path_above_label_rows";
// Every labeled pixel was cleared by the occlusion check (labeling/occlusion.h).
inline constexpr char kReasonPathOccluded[] = "path_occluded";

struct FrameLabelerOptions {
  ProjectionOptions projection;
  // width and height are replaced by the camera's (the frames are checked against it).
  LabelerOptions labeler;
  // A frame whose mean speed over the labeled path is below this gets no label.
  double min_speed_mps = 0.3;

  // `projection.`, `labeler.` and min_speed_mps (>= 0).
  Status Check() const;
};

struct FrameLabel {
  std::vector<ProjectedPathPoint> projected;  // the path in the image (empty: no_imu / not seen)
  LabelResult labels;                         // empty unless rows were labeled
  double mean_speed_mps = std::numeric_limits<double>::quiet_NaN();  // NaN: not labeled
  int labeled_pixels = 0;
  std::string reason;  // one of the kReason* above, empty when labeled

  bool labeled() const { return reason.empty(); }
};

// `path`, `metric` and `speed_mps` share their samples; `start_index` is the frame's sample
// (trajectory::StartIndex, -1 = none). The decision, in order:
//  - start_index < 0: no_imu;
//  - no path point in the image: robot_stopped if speed_mps[start_index] < min_speed_mps,
//    else path_not_in_view;
//  - LabelRows of the projected points with their metric; mean_speed_mps = mean of speed_mps
//    over the used points (0 if none); no labeled pixel: path_above_label_rows; mean speed
//    below min_speed_mps: robot_stopped.
// Each point's LabelPoint::time_s is path[j].t_s - path[start_index].t_s (used only with
// options.labeler.record_time).
FrameLabel LabelFrame(const Path& path, const std::vector<double>& metric,
                      const std::vector<double>& speed_mps, int start_index,
                      const Eigen::Isometry3d& cam_from_robot, const PinholeCamera& camera,
                      const FrameLabelerOptions& options);

}  // namespace roughlabel::labeling
