// Text and plot outputs of `roughlabel label` (SPEC §10). Internal to the label pipeline.
#pragma once

#include <deque>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "roughlabel/core/rig.h"
#include "roughlabel/core/sensor_data.h"
#include "roughlabel/pipeline/label_session.h"

namespace roughlabel::pipeline {

// One row of frames.csv.
struct FrameRow {
  int index = 0;
  double stamp_s = 0.0;
  double corrected_stamp_s = 0.0;  // stamp + time_offset_s (the IMU clock)
  int start_index = -1;            // -1: none
  double mean_speed_mps = std::numeric_limits<double>::quiet_NaN();
  int labeled_pixels = 0;
  std::string reason;   // empty when labeled
  int p2p_pixels = -1;  // with --p2p: pixels with a point-to-plane value (-2: from a rerun)
  std::string p2p_note;
};

// index,stamp,corrected_stamp,start_index,mean_speed_mps,labeled_pixels,reason
// [,p2p_pixels,p2p_note]. Stamps with 9 decimals; empty fields where there is no value.
std::string FramesCsv(const std::deque<FrameRow>& rows, bool p2p);

// t,a,metric,class,speed,yaw_rate per path sample.
std::string MetricCsv(const Path& path, const std::vector<double>& a,
                      const std::vector<double>& metric, const std::vector<double>& speed,
                      const std::vector<double>& yaw_rate, imu::ImuClasses classes);

// Raw a, the metric, the classes and the speed over time (the thesis's figs. 3.1-3.8).
cv::Mat SignalPlot(const Path& path, const std::vector<double>& a,
                   const std::vector<double>& metric, const std::vector<double>& speed,
                   const imu::ImuMetricOptions& metric_options, imu::ImuClasses classes);

// manifest.json: version, command line, flags, rig and calibration, input size and
// checksum, counts. Contains nothing that changes between identical runs (no times).
std::string ManifestJson(const LabelOptions& options, const Rig& rig, const LabelSummary& summary);

// FNV-1a 64 of the file; files over 1 GiB are hashed on their first, middle and last 64 MiB
// plus their size (reported as "fnv1a64-sampled") so that a manifest does not cost a second
// read of a 100 GB bag.
StatusOr<std::pair<std::string, std::string>> BagChecksum(const std::string& path);

}  // namespace roughlabel::pipeline
