// Felt precision (issue 20, occlusion): did a label land on the ground the robot was on when it
// felt the label's metric? Footprint precision (footprint.h) asks only whether the seen ground
// is near the driven path anywhere along it, so a label painted onto a nearer crest of the same
// path counts as right. Here each labeled pixel carries the time its path point was driven
// (`label --write_label_time`); the ground it sees (truth range, back-projected with the true
// camera pose) must lie under the vehicle at that time:
//   d = R(theta(t))^T (g_xy - p_xy(t)),
//   felt when |d_y| <= half_width_m and |d_x| <= half_length_m,
// p(t), theta(t) the true robot origin and heading interpolated at t (the sim's origin is the
// vehicle's centre; the rectangle is the ground between the four wheels). Pure.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "roughlabel/core/camera.h"
#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"
#include "roughlabel/evaluation/footprint.h"

namespace roughlabel::evaluation {

struct FeltCell {
  int64_t timed = 0;  // labeled pixels with a time inside the truth path and a truth range
  int64_t felt = 0;   // ... whose seen ground lay under the vehicle at that time
  FeltCell& operator+=(const FeltCell& o);
  std::optional<double> precision() const;  // felt / timed; nullopt when timed == 0
};

struct FeltCounts {
  std::array<FeltCell, kFootprintBins> bins;  // by the seen point's range (footprint.h)
  int64_t untimed = 0;   // labeled pixels with a truth range but no usable time
  int64_t unscored = 0;  // labeled pixels without truth (sky, above the truth rows)
  int images = 0;
  FeltCell All() const;
};

struct FeltOptions {
  double half_width_m = 0.7;   // half the track: the simulated vehicle's 1.4 m / 2
  double half_length_m = 1.0;  // half the wheelbase: 2 m / 2
};

// Pose of `path` (true planar poses, stamps increasing) at t_s: x, y linear, theta along the
// shorter arc, as trajectory::ResampleTrajectory interpolates, for one stamp and without its
// copy of the whole path (this runs once per painted row). False outside [front().t_s,
// back().t_s] and for an empty path.
bool PlanarPoseAt(const Path& path, double t_s, PathSample* pose);

// `label_time_s`: CV_32FC1, seconds after `frame_time_s` (NaN = no label); `range_m`: CV_32FC1
// truth camera z of the seen point (NaN = none); the same size. `camera`: the pinhole the
// truth was rendered in; `world_from_cam`: the true camera pose of the frame.
Status AccumulateFelt(const cv::Mat& label_time_s, const cv::Mat& range_m,
                      const PinholeCamera& camera, const Eigen::Isometry3d& world_from_cam,
                      double frame_time_s, const Path& truth_path, const FeltOptions& options,
                      FeltCounts* counts);

// Table for people: one row per range bin and "all".
std::string FormatFeltTable(const FeltCounts& counts, const FeltOptions& options);

}  // namespace roughlabel::evaluation
