// Seeded train/val/test split that keeps runs of consecutive frames together (neighbouring
// frames are near-duplicates: splitting them leaks test data into training). SPEC §12.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "roughlabel/core/status.h"

namespace roughlabel::dataset {

enum class Split { kTrain = 0, kVal = 1, kTest = 2 };
const char* SplitName(Split split);  // "train", "val", "test"

struct SplitOptions {
  double train_fraction = 0.6;
  double val_fraction = 0.2;  // test gets the rest (0.2 by default)
  // true: blocks are runs of consecutive frame indices, cut into pieces of at most
  // max_block_frames frames (`--split_by=run`, default); false: every frame is its own block
  // (`--split_by=frame`, the thesis's behaviour).
  bool keep_runs_together = true;
  int max_block_frames = 50;  // 5 s at 10 Hz
  uint64_t seed = 1;

  // Fractions in [0, 1] summing to at most 1; max_block_frames >= 1.
  Status Check() const;
};

// Blocks of positions into `frame_indices` (which must be strictly increasing).
std::vector<std::vector<size_t>> MakeSplitBlocks(const std::vector<int64_t>& frame_indices,
                                                 const SplitOptions& options);

// One split per frame. Blocks are shuffled with std::mt19937_64(seed) (our own Fisher–Yates,
// so the result is the same on every platform), then each block goes to the subset furthest
// below its target frame count. Errors: fractions outside [0, 1] or summing above 1, indices
// not strictly increasing.
StatusOr<std::vector<Split>> AssignSplits(const std::vector<int64_t>& frame_indices,
                                          const SplitOptions& options);

}  // namespace roughlabel::dataset
