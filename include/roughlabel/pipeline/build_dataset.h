// `roughlabel dataset`: a labeled session (SPEC §10 layout) becomes a training set (thesis
// §5.3, §5.4; SPEC §12): split, class weights, speed brackets, resized images, sub-images,
// patches, list files and a manifest. Output layout: docs/evaluation.md.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "roughlabel/core/status.h"
#include "roughlabel/dataset/class_weights.h"
#include "roughlabel/dataset/crops.h"
#include "roughlabel/dataset/speed_brackets.h"
#include "roughlabel/dataset/split.h"
#include "roughlabel/io/label_layout.h"

namespace roughlabel::pipeline {

struct DatasetOptions {
  // `roughlabel label` output directories (one per session). With several, output names get
  // an s<k>_ prefix and no split block spans two sessions.
  std::vector<std::string> labels_dirs;
  std::string out_dir;  // created; an earlier dataset there is replaced only with overwrite
  // Replace an earlier dataset in out_dir: only the files its dataset_files.txt lists.
  bool overwrite = false;
  std::string label_subdir = io::kLabelsImuDir;
  std::string image_subdir = io::kImagesDir;
  int num_classes = 4;
  int ignore_value = -1;  // -1 = num_classes
  dataset::SplitOptions split;
  bool write_brackets = true;
  dataset::SpeedBracketOptions brackets;
  bool write_resized = true;  // nearest-neighbour, images and labels (thesis §5.4.2.1)
  cv::Size resized_size{480, 360};
  bool write_subimage = true;  // bottom-centred crop (thesis §5.4.2.3, fig. 5.13)
  int subimage_width_px = 726;
  int subimage_height_px = 300;
  bool write_patches = true;      // thesis §5.3
  dataset::PatchOptions patches;  // num_classes / ignore_value are taken from above

  int EffectiveIgnore() const { return ignore_value < 0 ? num_classes : ignore_value; }
  // num_classes, ignore_value and the nested options (`split.`, `brackets.`, `patches.`, the
  // sizes of the enabled outputs).
  Status Check() const;
};

struct BracketSummary {
  std::string name;
  std::array<int, 3> frames{};    // train, val, test
  dataset::ClassWeights weights;  // over the bracket's training frames
};

struct DatasetSummary {
  std::string out_dir;
  int frames_listed = 0;     // rows of the frames.csv files (or label files without one)
  int frames_used = 0;       // with at least one labeled pixel
  int frames_unlabeled = 0;  // skipped: no labeled pixel / a reason in frames.csv
  int frames_without_speed = 0;
  bool has_speed = false;
  std::array<int, 3> split_frames{};  // train, val, test
  int split_blocks = 0;
  dataset::ClassWeights weights;  // over the training frames
  std::vector<BracketSummary> brackets;
  int64_t patches = 0;
};

StatusOr<DatasetSummary> BuildDataset(const DatasetOptions& options);

std::string FormatDatasetSummary(const DatasetSummary& summary);

}  // namespace roughlabel::pipeline
