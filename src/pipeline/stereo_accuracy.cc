#include "roughlabel/pipeline/stereo_accuracy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "frame_rectification.h"
#include "roughlabel/io/bag_reader.h"
#include "roughlabel/io/files.h"
#include "roughlabel/io/label_layout.h"
#include "roughlabel/io/rig_io.h"
#include "roughlabel/io/session_inputs.h"
#include "stereo_frames.h"

namespace roughlabel::pipeline {
namespace {

constexpr double kStepM = 0.001;  // histogram step of |error|
constexpr int kSteps = 20000;     // up to 20 m; larger errors go to the last step

// |error| histograms per range bin.
class ErrorBins {
 public:
  explicit ErrorBins(const std::vector<double>& edges)
      : edges_(edges),
        counts_(edges.size() - 1, std::vector<int64_t>(kSteps + 1, 0)),
        truth_(edges.size() - 1, 0) {}

  void Add(const cv::Mat& depth, const cv::Mat& truth) {
    for (int v = 0; v < truth.rows; ++v) {
      const float* t = truth.ptr<float>(v);
      const float* z = depth.empty() ? nullptr : depth.ptr<float>(v);
      for (int u = 0; u < truth.cols; ++u) {
        if (!std::isfinite(t[u])) continue;
        const int bin = Bin(t[u]);
        if (bin < 0) continue;
        ++truth_[bin];
        if (z == nullptr || !std::isfinite(z[u])) continue;
        const double e = std::abs(static_cast<double>(z[u]) - t[u]);
        ++counts_[bin][std::min<long>(kSteps, std::lround(e / kStepM))];
      }
    }
  }

  std::vector<RangeBinAccuracy> Result() const {
    std::vector<RangeBinAccuracy> out;
    for (size_t b = 0; b + 1 < edges_.size(); ++b) {
      RangeBinAccuracy r;
      r.min_m = edges_[b];
      r.max_m = edges_[b + 1];
      r.truth_pixels = truth_[b];
      for (int64_t c : counts_[b]) r.valid_pixels += c;
      r.median_abs_error_m = Quantile(b, 0.5, r.valid_pixels);
      r.p90_abs_error_m = Quantile(b, 0.9, r.valid_pixels);
      out.push_back(r);
    }
    return out;
  }

 private:
  int Bin(double z) const {
    for (size_t b = 0; b + 1 < edges_.size(); ++b) {
      if (z >= edges_[b] && z < edges_[b + 1]) return static_cast<int>(b);
    }
    return -1;
  }
  double Quantile(size_t b, double q, int64_t n) const {
    if (n == 0) return std::nan("");
    const int64_t rank = static_cast<int64_t>(std::ceil(q * n));  // 1-based
    int64_t seen = 0;
    for (int s = 0; s <= kSteps; ++s) {
      seen += counts_[b][s];
      if (seen >= rank) return s * kStepM;
    }
    return kSteps * kStepM;
  }
  std::vector<double> edges_;
  std::vector<std::vector<int64_t>> counts_;
  std::vector<int64_t> truth_;
};

// Feeds `bins` with every frame's depth against its truth/range image.
Status Accumulate(const io::BagReader& bag, const Rig& rig, const std::string& depth_topic,
                  const std::optional<StereoSource>& stereo, const Rectifier& rectifier,
                  const StereoAccuracyOptions& o, ErrorBins* bins, int* frames) {
  *frames = 0;
  const std::string range_dir = o.session_dir + "/truth/range";
  const Status read = ForEachFrameWithDepth(
      bag, rig.topics.image, depth_topic, stereo, rectifier,
      [&](const io::ImageFrame& image, const io::ImageFrame* depth) -> Status {
        if (o.max_frames > 0 && *frames >= o.max_frames) return Status::Error("enough frames");
        const std::string path = range_dir + "/" + io::FrameFileName(image.index, ".tiff");
        ROUGHLABEL_ASSIGN_OR_RETURN(const cv::Mat truth, io::ReadImage(path));
        if (truth.type() != CV_32FC1 || truth.size() != image.image.size()) {
          return Status::Error(path + " is not a CV_32FC1 image of the camera's size");
        }
        const cv::Mat z = depth != nullptr && depth->image.size() == truth.size() &&
                                  depth->image.type() == CV_32FC1
                              ? depth->image
                              : cv::Mat();
        bins->Add(z, truth);
        ++*frames;
        return Status::Ok();
      });
  if (!read.ok() && !(o.max_frames > 0 && *frames >= o.max_frames)) return read;
  return Status::Ok();
}

}  // namespace

StatusOr<StereoAccuracyReport> MeasureStereoAccuracy(const StereoAccuracyOptions& o) {
  ROUGHLABEL_RETURN_IF_ERROR(o.matcher.Check().WithContext("`matcher`"));
  if (o.range_edges_m.size() < 2) return Status::Error("`range_edges_m` needs two edges");
  const std::string rig_path = o.rig_path.empty() ? o.session_dir + "/truth/rig.yaml" : o.rig_path;
  ROUGHLABEL_ASSIGN_OR_RETURN(const Rig rig, io::LoadRig(rig_path));
  if (rig.topics.right_image.empty()) {
    return Status::Error(rig_path +
                         " names no `topics.right_image`; simulate with --depth_output stereo "
                         "or both");
  }
  const std::string bag_path = o.session_dir + "/session.bag";
  ROUGHLABEL_ASSIGN_OR_RETURN(auto bag, io::BagReader::Open(bag_path));
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto info, bag->ReadCameraInfo(rig.topics.camera_info));
  ROUGHLABEL_ASSIGN_OR_RETURN(const io::ResolvedCamera camera,
                              io::ResolveCamera(info, rig, bag_path));
  ROUGHLABEL_ASSIGN_OR_RETURN(const Rectifier rectifier,
                              RectifierFor(info, rig, camera, rig.topics.camera_info, bag_path));
  Rig stereo_rig = rig;
  stereo_rig.topics.depth.clear();  // the stereo source even when the bag has both
  ROUGHLABEL_ASSIGN_OR_RETURN(
      const std::optional<StereoSource> stereo,
      StereoSourceFor(*bag, stereo_rig, camera, rectifier, o.matcher, bag_path));

  StereoAccuracyReport report;
  ErrorBins stereo_bins(o.range_edges_m);
  ROUGHLABEL_RETURN_IF_ERROR(
      Accumulate(*bag, rig, "", stereo, rectifier, o, &stereo_bins, &report.frames));
  report.stereo.source = stereo->Describe();
  report.stereo.bins = stereo_bins.Result();
  if (!rig.topics.depth.empty()) {
    report.has_depth_topic = true;
    ErrorBins depth_bins(o.range_edges_m);
    int frames = 0;
    ROUGHLABEL_RETURN_IF_ERROR(
        Accumulate(*bag, rig, rig.topics.depth, std::nullopt, rectifier, o, &depth_bins, &frames));
    report.depth_topic.source = "depth topic " + rig.topics.depth;
    report.depth_topic.bins = depth_bins.Result();
  }
  return report;
}

std::string FormatStereoAccuracy(const StereoAccuracyReport& r) {
  std::ostringstream out;
  out << "frames: " << r.frames << "\n\n";
  out << "| depth | true range (m) | truth px | valid | median abs err (m) | p90 abs err (m) |\n"
      << "|---|---|---|---|---|---|\n";
  char line[256];
  for (const DepthAccuracy* d : {&r.stereo, r.has_depth_topic ? &r.depth_topic : nullptr}) {
    if (d == nullptr) continue;
    for (const RangeBinAccuracy& b : d->bins) {
      char range[48];
      if (b.max_m >= 1e8) {
        std::snprintf(range, sizeof(range), "> %g", b.min_m);
      } else {
        std::snprintf(range, sizeof(range), "%g-%g", b.min_m, b.max_m);
      }
      std::snprintf(line, sizeof(line), "| %s | %s | %lld | %.1f %% | %.3f | %.3f |\n",
                    d == &r.stereo ? "stereo (SGBM)" : "depth topic", range,
                    static_cast<long long>(b.truth_pixels), 100.0 * b.valid_fraction(),
                    b.median_abs_error_m, b.p90_abs_error_m);
      out << line;
    }
  }
  out << "\nstereo: " << r.stereo.source << "\n";
  return out.str();
}

}  // namespace roughlabel::pipeline
