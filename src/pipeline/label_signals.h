// Label a session, before the frames: the options refused early, the rig with the calibration
// over it, the IMU and odometry read and checked, the path and the IMU metric, and their files
// (path.csv, metric.csv, plots). Internal to the pipeline (label_session.cc).
#pragma once

#include <string>
#include <vector>

#include "roughlabel/core/rig.h"
#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"
#include "roughlabel/io/bag_reader.h"
#include "roughlabel/io/label_layout.h"
#include "roughlabel/pipeline/label_session.h"

namespace roughlabel::pipeline::internal {

// Everything computed before the frames are read.
struct Session {
  Rig rig;
  std::vector<ImuSample> imu;
  std::vector<SpeedSample> odom;
  // Aligned with `path`: the IMU samples the path was computed at.
  Path path;
  std::vector<double> a, metric, speed, yaw_rate;
};

// The options that can be refused before the bag is opened.
Status CheckOptions(const LabelOptions& o);
// The rig file, the calibration's extrinsics and time offset over it, the topic overrides.
Status LoadRig(const LabelOptions& o, Rig* rig);
// The IMU and odometry, checked (non-finite samples dropped and counted in the summary).
Status ReadSignals(const LabelOptions& o, const io::BagReader& bag, Session* s,
                   LabelSummary* summary);
// a, the metric, speed and yaw rate at the IMU stamps, and the path (eq. 4.1 or the given
// trajectory).
Status ComputePath(const LabelOptions& o, Session* s, LabelSummary* summary);
// path.csv, metric.csv and, with o.write_plots, the signal and path plots.
Status WriteSignalOutputs(const LabelOptions& o, const io::LabelLayout& out, const Session& s);

}  // namespace roughlabel::pipeline::internal
