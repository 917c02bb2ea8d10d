// roughlabel dataset --labels DIR --out DIR [...]  (SPEC §12, docs/evaluation.md)
#include <algorithm>
#include <iostream>

#include "commands.h"
#include "flags.h"
#include "roughlabel/pipeline/build_dataset.h"

DECLARE_int32(num_classes);  // evaluate_command.cc
DECLARE_int32(ignore);

DEFINE_string(labels, "",
              "dataset: a `roughlabel label` output directory (SPEC §10), or several separated "
              "by commas (one per session).");
DEFINE_string(label_subdir, "labels_imu", "dataset: class-image subdirectory (labels_p2p, ...).");
DEFINE_string(split_by, "run",
              "dataset: 'run' keeps blocks of consecutive frames in one split; "
              "'frame' splits frame by frame (the thesis).");
DEFINE_int32(split_block_frames, 50, "dataset: longest block of consecutive frames kept together.");
DEFINE_double(train_fraction, 0.6, "dataset: share of frames for training.");
DEFINE_double(val_fraction, 0.2, "dataset: share of frames for validation (test: the rest).");
DEFINE_double(bracket_kmh, 10.0, "dataset: width of the speed brackets in km/h (5 or 10).");
DEFINE_double(bracket_max_kmh, 40.0,
              "dataset: top of the last speed bracket; faster frames go "
              "into it.");
DEFINE_bool(resize, true, "dataset: write nearest-neighbour resized images and labels.");
DEFINE_int32(resize_width, 480, "dataset: resized width in pixels.");
DEFINE_int32(resize_height, 360, "dataset: resized height in pixels.");
DEFINE_bool(subimage, true, "dataset: write the bottom-centred sub-image in front of the robot.");
DEFINE_int32(subimage_width, 726, "dataset: sub-image width in pixels.");
DEFINE_int32(subimage_height, 300, "dataset: sub-image height in pixels.");
DEFINE_bool(patches, true, "dataset: sample labeled patches (thesis §5.3).");
DEFINE_int32(patch_size, 64, "dataset: patch side in pixels.");
DEFINE_int32(patch_stride, 32, "dataset: spacing of the patch-centre grid in pixels.");
DEFINE_int32(patch_region_width, 724, "dataset: width of the patch-centre region.");
DEFINE_int32(patch_region_height, 268, "dataset: height of the patch-centre region.");
DEFINE_int32(patch_bottom_margin, 32, "dataset: rows below the patch-centre region.");
DEFINE_double(patch_min_labeled, 0.6, "dataset: least labeled share of a kept patch.");

namespace roughlabel::apps {

int RunDataset(const Args& args) {
  if (!args.empty()) {
    return Fail("dataset", "unexpected argument '" + args[0] +
                               "'; usage: roughlabel dataset --labels DIR --out DIR");
  }
  if (FLAGS_split_by != "run" && FLAGS_split_by != "frame") {
    return Fail("dataset", "--split_by must be 'run' or 'frame', got '" + FLAGS_split_by + "'");
  }
  if (FLAGS_bracket_kmh <= 0 || FLAGS_bracket_max_kmh <= 0) {
    return Fail("dataset", "--bracket_kmh and --bracket_max_kmh must be positive");
  }
  if (FLAGS_resize_width <= 0 || FLAGS_resize_height <= 0 || FLAGS_patch_size <= 0 ||
      FLAGS_patch_stride <= 0) {
    return Fail("dataset",
                "--resize_width/--resize_height/--patch_size/--patch_stride must be "
                "positive");
  }
  pipeline::DatasetOptions o;
  for (size_t start = 0; start <= FLAGS_labels.size() && !FLAGS_labels.empty();) {
    const size_t comma = std::min(FLAGS_labels.find(',', start), FLAGS_labels.size());
    if (comma > start) o.labels_dirs.push_back(FLAGS_labels.substr(start, comma - start));
    start = comma + 1;
  }
  o.out_dir = FLAGS_out;
  o.label_subdir = FLAGS_label_subdir;
  o.num_classes = FLAGS_num_classes;
  o.ignore_value = FLAGS_ignore;
  o.split.keep_runs_together = FLAGS_split_by == "run";
  o.split.max_block_frames = FLAGS_split_block_frames;
  o.split.train_fraction = FLAGS_train_fraction;
  o.split.val_fraction = FLAGS_val_fraction;
  o.split.seed = static_cast<uint64_t>(FLAGS_seed);
  o.brackets.width_kmh = FLAGS_bracket_kmh;
  o.brackets.max_kmh = FLAGS_bracket_max_kmh;
  o.write_resized = FLAGS_resize;
  o.resized_size = cv::Size(FLAGS_resize_width, FLAGS_resize_height);
  o.write_subimage = FLAGS_subimage;
  o.subimage_width_px = FLAGS_subimage_width;
  o.subimage_height_px = FLAGS_subimage_height;
  o.write_patches = FLAGS_patches;
  o.patches.patch_size_px = FLAGS_patch_size;
  o.patches.stride_px = FLAGS_patch_stride;
  o.patches.region_width_px = FLAGS_patch_region_width;
  o.patches.region_height_px = FLAGS_patch_region_height;
  o.patches.bottom_margin_px = FLAGS_patch_bottom_margin;
  o.patches.min_labeled_fraction = FLAGS_patch_min_labeled;
  const auto summary = pipeline::BuildDataset(o);
  if (!summary.ok()) return Fail("dataset", summary.status().message());
  std::cout << pipeline::FormatDatasetSummary(*summary);
  return 0;
}

}  // namespace roughlabel::apps
