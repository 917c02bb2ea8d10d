#include "roughlabel/pipeline/evaluate_dirs.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "roughlabel/core/options_check.h"
#include "roughlabel/io/files.h"
#include "roughlabel/pipeline/simulate_session.h"

namespace roughlabel::pipeline {
namespace fs = std::filesystem;

namespace {

bool IsDirectory(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

// The directory holding the class images for `dir` (see EvaluateOptions).
StatusOr<std::string> ResolveLabelDir(const std::string& dir, const std::string& subdir,
                                      const char* flag) {
  if (dir.empty()) return Status::Error(std::string("--") + flag + " is required");
  if (!IsDirectory(dir)) {
    return Status::Error(std::string("--") + flag + " " + dir + " is not a directory");
  }
  if (!subdir.empty() && IsDirectory(dir + "/" + subdir)) return dir + "/" + subdir;
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::vector<std::string> pngs, io::ListFiles(dir, ".png"));
  if (!pngs.empty()) return dir;
  if (IsDirectory(dir + "/truth/terrain_p2p_class")) return dir + "/truth/terrain_p2p_class";
  return Status::Error(std::string("--") + flag + " " + dir + ": no .png class images in it" +
                       (subdir.empty() ? std::string() : " nor in " + dir + "/" + subdir) +
                       "; pass a directory of label PNGs or a `roughlabel label` output");
}

// Pairing key: the file name without .png; an all-digit name by its numeric value.
std::string PairKey(const std::string& path) {
  std::string stem = fs::path(path).stem().string();
  const bool digits =
      !stem.empty() && stem.size() <= 18 && std::all_of(stem.begin(), stem.end(), [](char c) {
        return std::isdigit(static_cast<unsigned char>(c));
      });
  if (digits) return std::to_string(std::stoll(stem));
  return stem;
}

bool KeyLess(const std::string& a, const std::string& b) {
  const bool da = !a.empty() && std::isdigit(static_cast<unsigned char>(a[0]));
  const bool db = !b.empty() && std::isdigit(static_cast<unsigned char>(b[0]));
  if (da && db && a.size() != b.size()) return a.size() < b.size();  // numeric order
  return a < b;
}

StatusOr<std::map<std::string, std::string>> KeyedFiles(const std::string& dir) {
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::vector<std::string> files, io::ListFiles(dir, ".png"));
  std::map<std::string, std::string> keyed;
  for (const std::string& name : files) {
    const std::string path = fs::path(name).is_absolute() ? name : dir + "/" + name;
    const std::string key = PairKey(path);
    const auto [it, inserted] = keyed.emplace(key, path);
    if (!inserted) {
      return Status::Error(path + " and " + it->second +
                           " have the same frame number; keep one of them");
    }
  }
  return keyed;
}

nlohmann::json Optional(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json FootprintCellJson(const evaluation::FootprintCell& c) {
  return {{"precision", Optional(c.precision())},
          {"recall", Optional(c.recall())},
          {"labeled", c.labeled},
          {"labeled_on_path", c.labeled_on_path},
          {"driven", c.driven},
          {"driven_labeled", c.driven_labeled}};
}

// "bins": one object per range bin (the cell's keys plus range and low_m), and "all".
template <typename Counts, typename CellJson>
void AddRangeBins(const Counts& counts, const CellJson& cell_json, nlohmann::json* j) {
  (*j)["bins"] = nlohmann::json::array();
  for (int b = 0; b < evaluation::kFootprintBins; ++b) {
    nlohmann::json bin = cell_json(counts.bins[b]);
    bin["range"] = evaluation::FootprintBinName(b);
    bin["low_m"] = evaluation::kFootprintBinLowM[b];
    (*j)["bins"].push_back(bin);
  }
  (*j)["all"] = cell_json(counts.All());
}

nlohmann::json FootprintToJson(const evaluation::FootprintCounts& f, double vehicle_width_m) {
  nlohmann::json j;
  j["vehicle_width_m"] = vehicle_width_m;
  j["images"] = f.images;
  j["labeled_unscored"] = f.labeled_unscored;
  AddRangeBins(f, FootprintCellJson, &j);
  return j;
}

nlohmann::json FeltToJson(const evaluation::FeltCounts& f, double width_m, double length_m) {
  nlohmann::json j;
  j["vehicle_width_m"] = width_m;
  j["vehicle_length_m"] = length_m;
  j["images"] = f.images;
  j["untimed"] = f.untimed;
  j["unscored"] = f.unscored;
  AddRangeBins(
      f,
      [](const evaluation::FeltCell& c) {
        return nlohmann::json{
            {"precision", Optional(c.precision())}, {"timed", c.timed}, {"felt", c.felt}};
      },
      &j);
  return j;
}

nlohmann::json RangeBinsJson(const std::vector<evaluation::EvaluationMetrics>& bins) {
  nlohmann::json j = nlohmann::json::array();
  for (int b = 0; b < static_cast<int>(bins.size()); ++b) {
    const evaluation::EvaluationMetrics& m = bins[b];
    nlohmann::json iou = nlohmann::json::array();
    for (const evaluation::ClassMetrics& c : m.classes) iou.push_back(Optional(c.iou));
    j.push_back({{"range", evaluation::FootprintBinName(b)},
                 {"low_m", evaluation::kFootprintBinLowM[b]},
                 {"pixels", m.pixels},
                 {"global_acc", Optional(m.global_accuracy)},
                 {"class_avg_acc", Optional(m.class_average_accuracy)},
                 {"mean_iou", Optional(m.mean_iou)},
                 {"per_class_iou", iou}});
  }
  return j;
}

// Coverage of `pred_dir`'s class images over the labeled pixels of `value_dir`'s float TIFFs
// (same frame names): every labeled frame counts, also one the prediction has no image for.
StatusOr<Coverage> EvaluateCoverage(const std::string& value_dir, const std::string& pred_dir,
                                    int num_classes) {
  ROUGHLABEL_ASSIGN_OR_RETURN(std::vector<std::string> files, io::ListFiles(value_dir, ".tiff"));
  std::sort(files.begin(), files.end());
  Coverage coverage;
  for (const std::string& name : files) {
    const std::string value_path = value_dir + "/" + fs::path(name).filename().string();
    ROUGHLABEL_ASSIGN_OR_RETURN(const cv::Mat value, io::ReadImage(value_path));
    if (value.type() != CV_32FC1) {
      return Status::Error(value_path + " is not a float image; coverage needs a label folder's " +
                           io::kLabelsImuValueDir + "/");
    }
    const cv::Mat labeled = value == value;  // not NaN
    coverage.labeled += cv::countNonZero(labeled);
    const std::string pred_path = pred_dir + "/" + fs::path(name).stem().string() + ".png";
    if (!io::FileExists(pred_path)) continue;
    ROUGHLABEL_ASSIGN_OR_RETURN(const cv::Mat pred, io::ReadImage(pred_path));
    if (pred.size() != value.size() || pred.channels() != 1) {
      return Status::Error(pred_path + " does not match " + value_path + " in size or channels");
    }
    cv::Mat pred16;
    pred.convertTo(pred16, CV_16U);
    coverage.valued += cv::countNonZero(labeled & (pred16 < num_classes));
  }
  return coverage;
}

}  // namespace

std::optional<double> Coverage::fraction() const {
  if (labeled == 0) return std::nullopt;
  return static_cast<double>(valued) / static_cast<double>(labeled);
}

Status EvaluateOptions::Check() const {
  ROUGHLABEL_CHECK_FIELD(vehicle_width_m > 0.0 && vehicle_width_m <= 10.0, "vehicle_width_m",
                         "in (0, 10] m (the footprint truth is +inf beyond 5 m)", vehicle_width_m);
  ROUGHLABEL_CHECK_FIELD(vehicle_length_m > 0.0 && vehicle_length_m <= 20.0, "vehicle_length_m",
                         "in (0, 20] m", vehicle_length_m);
  return InField("confusion", confusion.Check());
}

namespace {
evaluation::FeltOptions FeltOptionsOf(const EvaluateOptions& o) {
  return {0.5 * o.vehicle_width_m, 0.5 * o.vehicle_length_m};
}
}  // namespace

bool HasFootprintInputs(const std::string& sim_dir, const std::string& label_dir) {
  return IsDirectory(sim_dir + "/" + kTruthFootprintDir) &&
         IsDirectory(sim_dir + "/" + kTruthRangeDir) &&
         IsDirectory(label_dir + "/" + io::kLabelsImuValueDir);
}

StatusOr<evaluation::FootprintCounts> EvaluateFootprint(const std::string& sim_dir,
                                                        const std::string& label_dir,
                                                        double vehicle_width_m) {
  const std::string value_dir = label_dir + "/" + io::kLabelsImuValueDir;
  ROUGHLABEL_ASSIGN_OR_RETURN(std::vector<std::string> files, io::ListFiles(value_dir, ".tiff"));
  std::sort(files.begin(), files.end());
  evaluation::FootprintCounts counts;
  for (const std::string& name : files) {
    const std::string file = fs::path(name).filename().string();
    const std::string label_path = value_dir + "/" + file;
    const std::string distance_path = sim_dir + "/" + kTruthFootprintDir + "/" + file;
    const std::string range_path = sim_dir + "/" + kTruthRangeDir + "/" + file;
    if (!io::FileExists(distance_path) || !io::FileExists(range_path)) {
      return Status::Error(label_path + " has no footprint truth " + distance_path +
                           "; evaluate labels of this simulated session against its own folder");
    }
    ROUGHLABEL_ASSIGN_OR_RETURN(const cv::Mat label, io::ReadImage(label_path));
    ROUGHLABEL_ASSIGN_OR_RETURN(const cv::Mat distance, io::ReadImage(distance_path));
    ROUGHLABEL_ASSIGN_OR_RETURN(const cv::Mat range, io::ReadImage(range_path));
    ROUGHLABEL_RETURN_IF_ERROR(
        evaluation::AccumulateFootprint(label, distance, range, 0.5 * vehicle_width_m, &counts)
            .WithContext(label_path));
  }
  return counts;
}

StatusOr<EvaluationResult> EvaluateP2PLabels(const std::string& sim_dir,
                                             const std::string& label_dir) {
  EvaluateOptions eval;
  eval.gt_dir = sim_dir;  // resolves to truth/terrain_p2p_class
  eval.pred_dir = label_dir;
  eval.pred_subdir = io::kLabelsP2PDir;
  eval.allow_unpaired = true;              // frames without labels have no p2p file
  eval.confusion.skip_unpredicted = true;  // score the p2p value where it was computed
  eval.coverage_subdir = io::kLabelsImuValueDir;
  return EvaluateDirectories(eval);
}

StatusOr<EvaluationResult> EvaluateDirectories(const EvaluateOptions& options) {
  ROUGHLABEL_RETURN_IF_ERROR(options.Check());
  const evaluation::ConfusionOptions& co = options.confusion;
  EvaluationResult result;
  result.num_classes = co.num_classes;
  result.ignore_value = co.EffectiveIgnore();
  result.confusion = evaluation::ConfusionMatrix(co.num_classes);
  ROUGHLABEL_ASSIGN_OR_RETURN(result.gt_dir,
                              ResolveLabelDir(options.gt_dir, options.gt_subdir, "gt"));
  ROUGHLABEL_ASSIGN_OR_RETURN(result.pred_dir,
                              ResolveLabelDir(options.pred_dir, options.pred_subdir, "pred"));
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto gt_files, KeyedFiles(result.gt_dir));
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto pred_files, KeyedFiles(result.pred_dir));

  std::vector<std::string> keys;
  for (const auto& [key, path] : gt_files) {
    if (pred_files.count(key)) {
      keys.push_back(key);
    } else if (options.allow_unpaired) {
      result.unpaired.push_back(path);
    } else {
      return Status::Error(path + " has no prediction " + result.pred_dir + "/" +
                           fs::path(path).filename().string() +
                           "; pass --allow_unpaired to evaluate only the pairs");
    }
  }
  for (const auto& [key, path] : pred_files) {
    if (gt_files.count(key)) continue;
    if (!options.allow_unpaired) {
      return Status::Error(path + " has no ground truth " + result.gt_dir + "/" +
                           fs::path(path).filename().string() +
                           "; pass --allow_unpaired to evaluate only the pairs");
    }
    result.unpaired.push_back(path);
  }
  if (keys.empty()) {
    return Status::Error("no image pairs with the same name in " + result.gt_dir + " and " +
                         result.pred_dir);
  }
  std::sort(keys.begin(), keys.end(), KeyLess);
  const std::string range_dir = options.gt_dir + "/" + kTruthRangeDir;
  if (IsDirectory(range_dir))
    result.range_confusion = evaluation::MakeRangeConfusion(co.num_classes);
  for (const std::string& key : keys) {
    ImageEvaluation image;
    image.name = key;
    image.gt_path = gt_files.at(key);
    image.pred_path = pred_files.at(key);
    ROUGHLABEL_ASSIGN_OR_RETURN(const cv::Mat gt, io::ReadImage(image.gt_path));
    ROUGHLABEL_ASSIGN_OR_RETURN(const cv::Mat pred, io::ReadImage(image.pred_path));
    auto counts = evaluation::AccumulateConfusion(gt, pred, co, &result.confusion);
    if (!counts.ok()) {
      return counts.status().WithContext("ground truth " + image.gt_path + " vs prediction " +
                                         image.pred_path);
    }
    image.counts = *counts;
    if (result.range_confusion) {
      const std::string range_path =
          range_dir + "/" + fs::path(image.gt_path).stem().string() + ".tiff";
      if (!io::FileExists(range_path)) {
        return Status::Error(image.gt_path + " has no range truth " + range_path +
                             "; simulate the session again with this version");
      }
      ROUGHLABEL_ASSIGN_OR_RETURN(const cv::Mat range, io::ReadImage(range_path));
      ROUGHLABEL_RETURN_IF_ERROR(
          evaluation::AccumulateConfusionByRange(gt, pred, range, co, &*result.range_confusion)
              .WithContext(range_path));
    }
    result.images.push_back(image);
  }
  result.metrics = evaluation::ComputeMetrics(result.confusion);
  if (result.range_confusion) {
    for (const evaluation::ConfusionMatrix& m : *result.range_confusion) {
      result.range_metrics.push_back(evaluation::ComputeMetrics(m));
    }
  }
  if (!options.coverage_subdir.empty() &&
      IsDirectory(options.pred_dir + "/" + options.coverage_subdir)) {
    ROUGHLABEL_ASSIGN_OR_RETURN(result.coverage,
                                EvaluateCoverage(options.pred_dir + "/" + options.coverage_subdir,
                                                 result.pred_dir, co.num_classes));
  }
  result.vehicle_width_m = options.vehicle_width_m;
  if (HasFootprintInputs(options.gt_dir, options.pred_dir)) {
    ROUGHLABEL_ASSIGN_OR_RETURN(
        result.footprint,
        EvaluateFootprint(options.gt_dir, options.pred_dir, options.vehicle_width_m));
  }
  result.vehicle_length_m = options.vehicle_length_m;
  if (HasFeltInputs(options.gt_dir, options.pred_dir)) {
    ROUGHLABEL_ASSIGN_OR_RETURN(
        result.felt, EvaluateFelt(options.gt_dir, options.pred_dir, FeltOptionsOf(options)));
  }
  return result;
}

std::string FormatEvaluation(const EvaluationResult& r) {
  std::string out = "ground truth " + r.gt_dir + "\nprediction   " + r.pred_dir + "\n" +
                    std::to_string(r.images.size()) + " image pairs";
  if (!r.unpaired.empty()) out += ", " + std::to_string(r.unpaired.size()) + " unpaired skipped";
  out += ", " + std::to_string(r.num_classes) + " classes, ignore value " +
         std::to_string(r.ignore_value) + "\n";
  out += evaluation::FormatMetricsReport(r.metrics);
  if (!r.range_metrics.empty()) {
    std::vector<std::string> names;
    for (int b = 0; b < evaluation::kFootprintBins; ++b) {
      names.push_back(evaluation::FootprintBinName(b) + " m");
    }
    out += "\nper range of the seen ground point:\n" +
           evaluation::FormatComparisonTable(names, r.range_metrics);
  }
  if (r.coverage) {
    char line[160];
    std::snprintf(line, sizeof(line), "\ncoverage: %lld of %lld labeled pixels have a class",
                  static_cast<long long>(r.coverage->valued),
                  static_cast<long long>(r.coverage->labeled));
    out += line;
    if (const auto f = r.coverage->fraction()) {
      std::snprintf(line, sizeof(line), " (%.2f %%)", 100.0 * *f);
      out += line;
    }
    out += "\n";
  }
  if (r.footprint) out += "\n" + evaluation::FormatFootprintTable(*r.footprint, r.vehicle_width_m);
  if (r.felt) {
    out += "\n" + evaluation::FormatFeltTable(*r.felt,
                                              {0.5 * r.vehicle_width_m, 0.5 * r.vehicle_length_m});
  }
  return out;
}

std::string EvaluationToJson(const EvaluationResult& r) {
  const evaluation::EvaluationMetrics& m = r.metrics;
  nlohmann::json j;
  j["global_acc"] = Optional(m.global_accuracy);
  j["class_avg_acc"] = Optional(m.class_average_accuracy);
  j["mean_iou"] = Optional(m.mean_iou);
  j["pixels"] = m.pixels;
  j["correct"] = m.correct;
  j["unpredicted"] = m.unpredicted;
  j["num_classes"] = m.num_classes;
  j["ignore"] = r.ignore_value;
  j["per_class_iou"] = nlohmann::json::array();
  j["per_class_acc"] = nlohmann::json::array();
  j["unpredicted_per_class"] = nlohmann::json::array();
  j["gt_pixels_per_class"] = nlohmann::json::array();
  j["absent_classes"] = nlohmann::json::array();
  for (int i = 0; i < m.num_classes; ++i) {
    const evaluation::ClassMetrics& c = m.classes[i];
    j["per_class_iou"].push_back(Optional(c.iou));
    j["per_class_acc"].push_back(Optional(c.accuracy));
    j["unpredicted_per_class"].push_back(c.unpredicted);
    j["gt_pixels_per_class"].push_back(c.gt_pixels);
    if (c.absent) j["absent_classes"].push_back(i);
  }
  j["confusion"] = m.confusion;
  j["confusion_normalized"] = nlohmann::json::array();
  for (const auto& row : m.confusion_normalized) {
    nlohmann::json jr = nlohmann::json::array();
    for (const auto& v : row) jr.push_back(Optional(v));
    j["confusion_normalized"].push_back(jr);
  }
  j["gt_dir"] = r.gt_dir;
  j["pred_dir"] = r.pred_dir;
  j["images"] = r.images.size();
  j["per_image"] = nlohmann::json::array();
  for (const ImageEvaluation& image : r.images) {
    j["per_image"].push_back({{"name", image.name},
                              {"gt", image.gt_path},
                              {"pred", image.pred_path},
                              {"pixels", image.counts.pixels},
                              {"correct", image.counts.correct},
                              {"ignored", image.counts.ignored},
                              {"unpredicted", image.counts.unpredicted}});
  }
  j["unpaired"] = r.unpaired;
  if (r.footprint) j["footprint"] = FootprintToJson(*r.footprint, r.vehicle_width_m);
  if (r.felt) j["felt"] = FeltToJson(*r.felt, r.vehicle_width_m, r.vehicle_length_m);
  if (!r.range_metrics.empty()) j["range_bins"] = RangeBinsJson(r.range_metrics);
  if (r.coverage) {
    j["coverage"] = {{"labeled", r.coverage->labeled},
                     {"valued", r.coverage->valued},
                     {"fraction", Optional(r.coverage->fraction())}};
  }
  return j.dump(2) + "\n";
}

}  // namespace roughlabel::pipeline
