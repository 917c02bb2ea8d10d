// The plan of a training set (thesis §5.3, §5.4; SPEC §12), made before any file is written:
// each frame's split and speed bracket, and the class weights of the whole set and of each
// bracket. Pure: the labeled frames of every session in, the plan out (pipeline/
// build_dataset reads the label directories and writes what the plan says).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "roughlabel/core/status.h"
#include "roughlabel/dataset/class_weights.h"
#include "roughlabel/dataset/speed_brackets.h"
#include "roughlabel/dataset/split.h"

namespace roughlabel::dataset {

// One labeled frame (at least one labeled pixel), in session order, then frame order.
struct PlanFrame {
  int session = 0;               // sessions are numbered from 0 in the order given
  int64_t index = 0;             // frame index in its session, strictly increasing within it
  double speed_mps = 0.0;        // mean speed over the labeled path; NaN when unknown
  ClassFrequencies frequencies;  // of its label image
};

struct PlanOptions {
  int num_classes = 4;
  SplitOptions split;
  bool brackets = true;  // plan per-speed-bracket sets (needs speeds)
  SpeedBracketOptions bracket_options;
  bool has_speed = true;  // the frames carry speeds (a frames.csv was there)

  // num_classes in 1..255, `split.` and `bracket_options.` in range.
  Status Check() const;
};

// Class weights (eq. 5.3) over the training frames of a set, or over all of it when it has
// none.
struct WeightsPlan {
  ClassFrequencies frequencies;
  ClassWeights weights;
  std::string computed_over;  // "12 training frames" / "all 3 frames (no training frame)"
};

struct BracketPlan {
  SpeedBracket bracket;
  std::vector<size_t> frames;         // positions into the plan's frames
  std::array<int, 3> split_frames{};  // train, val, test
  WeightsPlan weights;                // only when `frames` is not empty
};

struct DatasetPlan {
  std::vector<Split> splits;  // one per frame
  std::vector<int> brackets;  // one per frame: SpeedBracketIndex, -1 without a speed
  int split_blocks = 0;
  std::array<int, 3> split_frames{};  // train, val, test
  int frames_without_speed = 0;
  WeightsPlan weights;                     // of the whole set
  std::vector<SpeedBracket> all_brackets;  // MakeSpeedBrackets(bracket_options)
  std::vector<BracketPlan> bracket_sets;   // when options.brackets and options.has_speed
};

// Splits run on the frame indices made increasing over the sessions, with a gap between two
// sessions so that no block spans both. Errors: those of AssignSplits.
StatusOr<DatasetPlan> PlanDataset(const std::vector<PlanFrame>& frames, const PlanOptions& options);

// Adds `from`'s counts to `to` (same number of classes).
void AddFrequencies(const ClassFrequencies& from, ClassFrequencies* to);

}  // namespace roughlabel::dataset
