// Felt precision of a label folder against a simulated session's truth (evaluation/
// felt_footprint.h): reads labels_time/, the label folder's frames.csv (corrected stamps), and
// the session's truth/range/, truth/frames.csv (true camera poses), truth/rig.yaml (camera)
// and truth/trajectory.csv (true planar path).
#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "roughlabel/io/files.h"
#include "roughlabel/io/label_layout.h"
#include "roughlabel/io/rig_io.h"
#include "roughlabel/pipeline/evaluate_dirs.h"
#include "roughlabel/pipeline/simulate_session.h"

namespace roughlabel::pipeline {
namespace fs = std::filesystem;

namespace {

struct TruthFrame {
  double stamp_s = 0.0;  // the image's header stamp, as in the bag
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
};

// truth/frames.csv: frame index -> its stamp and world_from_cam (cam_x, cam_y, cam_z,
// cam_qw..cam_qz).
StatusOr<std::map<int64_t, TruthFrame>> ReadTruthFrames(const std::string& path) {
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::string text, io::ReadFile(path));
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) return Status::Error(path + " is empty");
  const std::vector<std::string> header = io::SplitCsvLine(line);
  const char* const kNames[] = {"index",  "cam_x",  "cam_y",  "cam_z",  "cam_qw",
                                "cam_qx", "cam_qy", "cam_qz", "stamp_s"};
  constexpr int kColumns = 9;
  int column[kColumns];
  for (int k = 0; k < kColumns; ++k) {
    const auto it = std::find(header.begin(), header.end(), kNames[k]);
    if (it == header.end()) {
      return Status::Error(path + " has no column " + kNames[k] +
                           "; simulate the session again with this version");
    }
    column[k] = static_cast<int>(it - header.begin());
  }
  std::map<int64_t, TruthFrame> frames;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::vector<std::string> f = io::SplitCsvLine(line);
    double value[kColumns];
    for (int k = 0; k < kColumns; ++k) {
      const std::string& s = column[k] < static_cast<int>(f.size()) ? f[column[k]] : "";
      const auto r = std::from_chars(s.data(), s.data() + s.size(), value[k]);
      if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) {
        return Status::Error(path + " line " + std::to_string(line_number) + ": column " +
                             kNames[k] + " is not a number");
      }
    }
    TruthFrame frame;
    frame.stamp_s = value[8];
    frame.world_from_cam.linear() =
        Eigen::Quaterniond(value[4], value[5], value[6], value[7]).normalized().toRotationMatrix();
    frame.world_from_cam.translation() = Eigen::Vector3d(value[1], value[2], value[3]);
    frames[static_cast<int64_t>(value[0])] = frame;
  }
  return frames;
}

}  // namespace

bool HasFeltInputs(const std::string& sim_dir, const std::string& label_dir) {
  std::error_code ec;
  return fs::is_directory(label_dir + "/" + io::kLabelsTimeDir, ec) &&
         fs::is_directory(sim_dir + "/" + kTruthRangeDir, ec) &&
         fs::exists(sim_dir + "/truth/frames.csv", ec) &&
         fs::exists(sim_dir + "/truth/trajectory.csv", ec) &&
         fs::exists(sim_dir + "/truth/rig.yaml", ec);
}

StatusOr<evaluation::FeltCounts> EvaluateFelt(const std::string& sim_dir,
                                              const std::string& label_dir,
                                              const evaluation::FeltOptions& options) {
  ROUGHLABEL_ASSIGN_OR_RETURN(const Rig rig, io::LoadRig(sim_dir + "/truth/rig.yaml"));
  ROUGHLABEL_ASSIGN_OR_RETURN(const Path truth_path,
                              io::ReadTrajectoryCsv(sim_dir + "/truth/trajectory.csv"));
  const std::string truth_frames_path = sim_dir + "/truth/frames.csv";
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto truth_frames, ReadTruthFrames(truth_frames_path));
  const io::LabelLayout layout(label_dir);
  ROUGHLABEL_ASSIGN_OR_RETURN(const io::FramesTable frames, io::ReadFramesCsv(layout));
  std::map<int64_t, const io::FrameRow*> label_rows;
  for (const io::FrameRow& row : frames.rows) label_rows[row.index] = &row;

  const std::string time_dir = layout.Path(io::kLabelsTimeDir);
  ROUGHLABEL_ASSIGN_OR_RETURN(std::vector<std::string> files, io::ListFiles(time_dir, ".tiff"));
  std::sort(files.begin(), files.end());
  evaluation::FeltCounts counts;
  for (const std::string& name : files) {
    const std::string file = fs::path(name).filename().string();
    const std::string time_path = time_dir + "/" + file;
    const std::string range_path = sim_dir + "/" + kTruthRangeDir + "/" + file;
    int64_t index = -1;
    const std::string stem = fs::path(file).stem().string();
    const auto r = std::from_chars(stem.data(), stem.data() + stem.size(), index);
    if (r.ec != std::errc() || r.ptr != stem.data() + stem.size()) {
      return Status::Error(time_path + ": not a frame file (NNNNNN.tiff)");
    }
    const auto truth = truth_frames.find(index);
    const auto row = label_rows.find(index);
    if (truth == truth_frames.end()) {
      return Status::Error(time_path + ": frame " + std::to_string(index) + " is not in " +
                           truth_frames_path +
                           "; evaluate labels of this simulated session against its own folder");
    }
    if (row == label_rows.end()) {
      return Status::Error(time_path + ": frame " + std::to_string(index) + " has no row in " +
                           layout.Path(io::kFramesCsv) + "; relabel the folder");
    }
    if (!io::FileExists(range_path)) {
      return Status::Error(time_path + " has no range truth " + range_path +
                           "; simulate the session again with this version");
    }
    // Frames pair by index: the stamps say whether both sides numbered the same images.
    if (std::abs(row->second->stamp_s - truth->second.stamp_s) > 1e-6) {
      char stamps[96];
      std::snprintf(stamps, sizeof(stamps), "%.9f s in the labels, %.9f s in the truth",
                    row->second->stamp_s, truth->second.stamp_s);
      return Status::Error(time_path + ": frame " + std::to_string(index) + " has stamp " + stamps +
                           "; evaluate labels of this simulated session against its " +
                           "own folder");
    }
    ROUGHLABEL_ASSIGN_OR_RETURN(const cv::Mat label_time, io::ReadImage(time_path));
    ROUGHLABEL_ASSIGN_OR_RETURN(const cv::Mat range, io::ReadImage(range_path));
    ROUGHLABEL_RETURN_IF_ERROR(
        evaluation::AccumulateFelt(label_time, range, rig.camera, truth->second.world_from_cam,
                                   row->second->corrected_stamp_s, truth_path, options, &counts)
            .WithContext(time_path));
  }
  return counts;
}

}  // namespace roughlabel::pipeline
