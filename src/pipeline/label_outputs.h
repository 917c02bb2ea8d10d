// Text and plot outputs of `roughlabel label` (SPEC §10): metric.csv, the signal plot,
// manifest.json (frames.csv is io/label_layout.h's). Internal to the label pipeline.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "roughlabel/core/rig.h"
#include "roughlabel/core/sensor_data.h"
#include "roughlabel/pipeline/label_session.h"

namespace roughlabel::pipeline {

// The depth-fusion parameters of a fused p2p run (issue 20 part 1), as the manifest's
// settings.p2p_fusion records them and the run identity compares them (which adds the mode).
nlohmann::ordered_json P2PFusionParametersJson(const LabelOptions& o);

// t,a,metric,class,speed,yaw_rate per path sample.
std::string MetricCsv(const Path& path, const std::vector<double>& a,
                      const std::vector<double>& metric, const std::vector<double>& speed,
                      const std::vector<double>& yaw_rate, imu::ImuClasses classes);

// Raw a, the metric, the classes and the speed over time (the thesis's figs. 3.1-3.8).
cv::Mat SignalPlot(const Path& path, const std::vector<double>& a,
                   const std::vector<double>& metric, const std::vector<double>& speed,
                   const imu::ImuMetricOptions& metric_options,
                   const imu::SpeedNormalizationOptions& speed_normalization,
                   imu::ImuClasses classes);

// manifest.json of a finished run: version, "complete": true, command line, flags, rig and
// calibration, input size and checksum, counts, and the run's identity (label_out_folder.h).
// Contains nothing that changes between identical runs (no times). `bag_checksum` is
// BagChecksum(bag) (method, value), or the one an extracted frames folder recorded for the bag;
// an error leaves it out.
std::string ManifestJson(const LabelOptions& options, const Rig& rig, const LabelSummary& summary,
                         const nlohmann::ordered_json& run_identity,
                         const StatusOr<std::pair<std::string, std::string>>& bag_checksum);

// FNV-1a 64 of the file; files over 1 GiB are hashed on their first, middle and last 64 MiB
// plus their size (reported as "fnv1a64-sampled") so that a manifest does not cost a second
// read of a 100 GB bag.
StatusOr<std::pair<std::string, std::string>> BagChecksum(const std::string& path);

}  // namespace roughlabel::pipeline
