// The output layout of `roughlabel label` (SPEC §10), the one place its names are spelled:
// folder names, the frame file name (NNNNNN + extension, NNNNNN = 0-based order of the
// image messages), the per-session files, and frames.csv's writer and reader side by side.
//
//   DIR/images/NNNNNN.png  labels_imu/  labels_imu_value/  velocity_mask/  overlays/
//   labels_time/ (optional)
//   labels_p2p/  p2p_distance/  plots/imu_signal.png  plots/path.png
//   frames.csv  path.csv  metric.csv  manifest.json
// With `label --frames F`, images is a relative symlink to F/images (io/frames_layout.h).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "roughlabel/core/status.h"
#include "roughlabel/io/output_dir.h"

namespace roughlabel::io {

// Folders of a label directory.
inline constexpr char kImagesDir[] = "images";                    // RGB frames, .png
inline constexpr char kLabelsImuDir[] = "labels_imu";             // uint8 IMU classes, .png
inline constexpr char kLabelsImuValueDir[] = "labels_imu_value";  // float metric, .tiff
inline constexpr char kVelocityMaskDir[] = "velocity_mask";       // float speed, .tiff
// With `label --write_label_time`: per labeled pixel, when the path point that painted it was
// driven, seconds after the frame's corrected stamp (frames.csv), float .tiff, NaN elsewhere.
inline constexpr char kLabelsTimeDir[] = "labels_time";
inline constexpr char kLabelsP2PDir[] = "labels_p2p";      // uint8 p2p classes, .png
inline constexpr char kP2PDistanceDir[] = "p2p_distance";  // float metres, .tiff
inline constexpr char kOverlaysDir[] = "overlays";         // for people, .jpg / .png
inline constexpr char kOverlaysP2PDir[] = "overlays_p2p";  // the p2p classes, same
inline constexpr char kPlotsDir[] = "plots";

// Files of a label directory.
inline constexpr char kFramesCsv[] = "frames.csv";
inline constexpr char kPathCsv[] = "path.csv";
inline constexpr char kMetricCsv[] = "metric.csv";
inline constexpr char kManifestJson[] = "manifest.json";
inline constexpr char kImuSignalPlot[] = "imu_signal.png";  // in plots/
inline constexpr char kPathPlot[] = "path.png";             // in plots/

// Every file `roughlabel label` writes in its folder (the lists above; overlays .jpg and
// .png): what `--overwrite` may remove and what counts as the tool's own in a reused folder.
OutputLayout LabelDirLayout();

// "000042" for frame 42 (at least six digits).
std::string FrameStem(int64_t index);
// "000042.png" for (42, ".png"); `extension` includes its dot.
std::string FrameFileName(int64_t index, const std::string& extension);

// Paths inside one label directory; plain string joins ("DIR/name"), nothing is touched.
class LabelLayout {
 public:
  explicit LabelLayout(std::string dir) : dir_(std::move(dir)) {}
  const std::string& dir() const { return dir_; }
  // DIR/name, for a folder or a file of the lists above.
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }
  // DIR/folder/NNNNNN<extension>.
  std::string FramePath(const std::string& folder, int64_t index,
                        const std::string& extension) const {
    return Path(folder) + "/" + FrameFileName(index, extension);
  }
  std::string PlotPath(const std::string& name) const { return Path(kPlotsDir) + "/" + name; }

 private:
  std::string dir_;
};

// One row of frames.csv: one camera frame and why it has no label, if it has none.
struct FrameRow {
  int64_t index = 0;
  double stamp_s = 0.0;
  double corrected_stamp_s = 0.0;  // stamp + time_offset_s (the IMU clock)
  int64_t start_index = -1;        // -1: none
  double mean_speed_mps = std::numeric_limits<double>::quiet_NaN();  // NaN: none
  int64_t labeled_pixels = 0;
  std::string reason;       // empty when labeled
  int64_t p2p_pixels = -1;  // with --p2p: pixels with a point-to-plane value (-1: none)
  std::string p2p_note;
};

struct FramesTable {
  std::vector<FrameRow> rows;  // file order
  bool has_p2p = false;        // the p2p_pixels, p2p_note columns are there
};

// The text of frames.csv: header
// index,stamp,corrected_stamp,start_index,mean_speed_mps,labeled_pixels,reason
// [,p2p_pixels,p2p_note]; stamps with 9 decimals, the speed with 6; empty fields where there
// is no value (start_index -1, NaN speed, p2p_pixels < 0).
std::string FormatFramesCsv(const std::vector<FrameRow>& rows, bool with_p2p);

// Reads what FormatFramesCsv writes, by column name (any order, other columns ignored). The
// seven columns above are required (an error names a missing one); the p2p pair is optional.
// Fields may be double-quoted (RFC 4180); blank lines are skipped. `source` names the text
// in errors ("DIR/frames.csv line 7: ...").
StatusOr<FramesTable> ParseFramesCsv(const std::string& text, const std::string& source);

// Writes / reads DIR/frames.csv (written atomically).
Status WriteFramesCsv(const LabelLayout& layout, const std::vector<FrameRow>& rows, bool with_p2p);
StatusOr<FramesTable> ReadFramesCsv(const LabelLayout& layout);

// Splits one CSV line into fields (double quotes handled, "" inside quotes is a quote).
std::vector<std::string> SplitCsvLine(const std::string& line);

}  // namespace roughlabel::io
