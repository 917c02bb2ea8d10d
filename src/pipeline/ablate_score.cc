#include "ablate_score.h"

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <sstream>

#include "roughlabel/evaluation/terrain_separation.h"
#include "roughlabel/io/files.h"
#include "roughlabel/io/label_layout.h"
#include "roughlabel/io/rig_io.h"
#include "roughlabel/pipeline/compare_labels.h"
#include "roughlabel/pipeline/evaluate_dirs.h"

namespace roughlabel::pipeline {
namespace {

// The rows of a CSV with a header, as column -> text; an error names the file and the column.
StatusOr<std::vector<std::map<std::string, std::string>>> ReadCsv(
    const std::string& path, const std::vector<std::string>& columns) {
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::string text, io::ReadFile(path));
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) return Status::Error(path + ": empty (expected a CSV header)");
  const std::vector<std::string> header = io::SplitCsvLine(line);
  std::vector<int> index;
  for (const std::string& c : columns) {
    int found = -1;
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == c) found = static_cast<int>(i);
    }
    if (found < 0) return Status::Error(path + ": no column `" + c + "`");
    index.push_back(found);
  }
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = io::SplitCsvLine(line);
    std::map<std::string, std::string> row;
    for (size_t k = 0; k < columns.size(); ++k) {
      row[columns[k]] = index[k] < static_cast<int>(cells.size()) ? cells[index[k]] : "";
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

double ToDouble(const std::string& s) {
  if (s.empty()) return NAN;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return *end == '\0' ? v : NAN;
}

// The metric samples on one surface (see the header), joined to the truth by stamp (both are
// at the IMU stamps; a trajectory may leave some out of metric.csv).
StatusOr<std::optional<double>> TerrainEta2FromFiles(const std::string& metric_csv,
                                                     const std::string& terrain_csv) {
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto metric, ReadCsv(metric_csv, {"t", "metric", "speed"}));
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto truth,
                              ReadCsv(terrain_csv, {"t", "surface", "front_axle", "rear_axle"}));
  if (metric.empty()) return std::optional<double>();
  const double t0 = ToDouble(metric.front().at("t")), t1 = ToDouble(metric.back().at("t"));
  std::vector<evaluation::TerrainSample> samples;
  size_t j = 0;
  for (const auto& m : metric) {
    const double t = ToDouble(m.at("t"));
    while (j < truth.size() && ToDouble(truth[j].at("t")) < t - 1e-6) ++j;
    if (j == truth.size()) break;
    if (std::fabs(ToDouble(truth[j].at("t")) - t) > 1e-6) continue;
    const auto& tr = truth[j];
    if (tr.at("surface") != tr.at("front_axle") || tr.at("surface") != tr.at("rear_axle")) {
      continue;
    }
    const double v = ToDouble(m.at("speed")), value = ToDouble(m.at("metric"));
    if (t < t0 + 0.5 || t > t1 - 0.5 || !(v > 1.0) || !std::isfinite(value)) continue;
    samples.push_back({tr.at("surface"), value});
  }
  return evaluation::TerrainEta2(samples);
}

}  // namespace

StatusOr<std::vector<evaluation::AblationValue>> ScoreSessionVariant(const ScoreInputs& in) {
  std::vector<evaluation::AblationValue> out;
  auto add = [&](const char* metric, double value) {
    if (std::isfinite(value)) out.push_back({in.session, in.variant, metric, value});
  };
  if (in.frames > 0) add("labeled_frames_pct", 100.0 * in.labeled_frames / in.frames);
  if (!in.reference_dir.empty() && in.categorical) {
    ROUGHLABEL_ASSIGN_OR_RETURN(
        const LabelAgreement agreement,
        CompareLabelSets(in.labels_dir, in.reference_dir, io::kLabelsImuDir, in.no_information));
    if (agreement.union_pixels > 0) add("imu_agreement_pct", 100.0 * agreement.agreement());
  }
  if (in.sim_dir.empty()) return out;
  const io::LabelLayout layout(in.labels_dir);
  ROUGHLABEL_ASSIGN_OR_RETURN(
      const std::optional<double> eta2,
      TerrainEta2FromFiles(layout.Path(io::kMetricCsv), in.sim_dir + "/truth/terrain.csv"));
  if (eta2) add("imu_terrain_eta2", *eta2);
  if (HasFootprintInputs(in.sim_dir, in.labels_dir)) {
    ROUGHLABEL_ASSIGN_OR_RETURN(
        const evaluation::FootprintCounts footprint,
        EvaluateFootprint(in.sim_dir, in.labels_dir, EvaluateOptions{}.vehicle_width_m));
    const evaluation::FootprintCell all = footprint.All();
    if (const auto p = all.precision()) add("footprint_precision_pct", 100.0 * *p);
    if (const auto r = all.recall()) add("footprint_recall_pct", 100.0 * *r);
  }
  if (HasFeltInputs(in.sim_dir, in.labels_dir)) {
    const EvaluateOptions defaults;
    ROUGHLABEL_ASSIGN_OR_RETURN(
        const evaluation::FeltCounts felt,
        EvaluateFelt(in.sim_dir, in.labels_dir,
                     {0.5 * defaults.vehicle_width_m, 0.5 * defaults.vehicle_length_m}));
    if (const auto p = felt.All().precision()) add("felt_precision_pct", 100.0 * *p);
  }
  if (in.p2p) {
    ROUGHLABEL_ASSIGN_OR_RETURN(const EvaluationResult result,
                                EvaluateP2PLabels(in.sim_dir, in.labels_dir));
    if (result.metrics.mean_iou) add("p2p_mean_iou_pct", 100.0 * *result.metrics.mean_iou);
    if (result.metrics.class_average_accuracy) {
      add("p2p_class_avg_acc_pct", 100.0 * *result.metrics.class_average_accuracy);
    }
    if (result.coverage && result.coverage->fraction()) {
      add("p2p_coverage_pct", 100.0 * *result.coverage->fraction());
    }
  }
  if (in.used_rig != nullptr) {
    ROUGHLABEL_ASSIGN_OR_RETURN(const Rig truth, io::LoadRig(in.sim_dir + "/truth/rig.yaml"));
    const Eigen::AngleAxisd rotation(truth.cam_from_robot.linear().transpose() *
                                     in.used_rig->cam_from_robot.linear());
    add("rotation_error_deg", rotation.angle() * 180.0 / M_PI);
    // The camera's position in the robot frame: robot_from_cam's translation.
    const Eigen::Vector3d position_error = truth.cam_from_robot.inverse().translation() -
                                           in.used_rig->cam_from_robot.inverse().translation();
    add("translation_error_cm", 100.0 * position_error.norm());
    add("time_offset_error_ms",
        1000.0 * std::fabs(in.used_rig->time_offset_s - truth.time_offset_s));
  }
  return out;
}

}  // namespace roughlabel::pipeline
