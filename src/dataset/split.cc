#include "roughlabel/dataset/split.h"

#include <algorithm>
#include <random>
#include <sstream>

#include "roughlabel/core/options_check.h"

namespace roughlabel::dataset {

const char* SplitName(Split split) {
  switch (split) {
    case Split::kTrain:
      return "train";
    case Split::kVal:
      return "val";
    case Split::kTest:
      return "test";
  }
  return "?";
}

std::vector<std::vector<size_t>> MakeSplitBlocks(const std::vector<int64_t>& frame_indices,
                                                 const SplitOptions& options) {
  std::vector<std::vector<size_t>> blocks;
  const size_t max_block =
      options.keep_runs_together ? static_cast<size_t>(std::max(1, options.max_block_frames)) : 1;
  for (size_t k = 0; k < frame_indices.size(); ++k) {
    const bool continues = !blocks.empty() && frame_indices[k] == frame_indices[k - 1] + 1 &&
                           blocks.back().size() < max_block;
    if (!continues) blocks.emplace_back();
    blocks.back().push_back(k);
  }
  return blocks;
}

namespace {

// Uniform integer in [0, n) by rejection from the raw 64-bit engine output: the same on every
// platform (std::uniform_int_distribution is not).
uint64_t UniformBelow(std::mt19937_64& rng, uint64_t n) {
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  uint64_t x;
  do {
    x = rng();
  } while (x >= limit);
  return x % n;
}

}  // namespace

StatusOr<std::vector<Split>> AssignSplits(const std::vector<int64_t>& frame_indices,
                                          const SplitOptions& options) {
  const double test_fraction = 1.0 - options.train_fraction - options.val_fraction;
  if (options.train_fraction < 0 || options.val_fraction < 0 || test_fraction < -1e-9) {
    std::ostringstream s;
    s << "split fractions train " << options.train_fraction << " and val " << options.val_fraction
      << " must be in [0, 1] and sum to at most 1";
    return Status::Error(s.str());
  }
  for (size_t k = 1; k < frame_indices.size(); ++k) {
    if (frame_indices[k] <= frame_indices[k - 1]) {
      return Status::Error("frame indices must be strictly increasing, got " +
                           std::to_string(frame_indices[k - 1]) + " then " +
                           std::to_string(frame_indices[k]));
    }
  }
  std::vector<std::vector<size_t>> blocks = MakeSplitBlocks(frame_indices, options);
  std::mt19937_64 rng(options.seed);
  for (size_t k = blocks.size(); k > 1; --k) {
    std::swap(blocks[k - 1], blocks[UniformBelow(rng, k)]);
  }
  const double total = static_cast<double>(frame_indices.size());
  const double target[3] = {options.train_fraction * total, options.val_fraction * total,
                            std::max(0.0, test_fraction) * total};
  double assigned[3] = {0, 0, 0};
  std::vector<Split> splits(frame_indices.size(), Split::kTrain);
  for (const auto& block : blocks) {
    int best = 0;
    double best_deficit = target[0] - assigned[0];
    for (int s = 1; s < 3; ++s) {
      const double deficit = target[s] - assigned[s];
      if (deficit > best_deficit + 1e-9) {
        best = s;
        best_deficit = deficit;
      }
    }
    for (size_t k : block) splits[k] = static_cast<Split>(best);
    assigned[best] += static_cast<double>(block.size());
  }
  return splits;
}

Status SplitOptions::Check() const {
  ROUGHLABEL_CHECK_FIELD(InRange(train_fraction, 0.0, 1.0), "train_fraction", "in [0, 1]",
                         train_fraction);
  ROUGHLABEL_CHECK_FIELD(InRange(val_fraction, 0.0, 1.0), "val_fraction", "in [0, 1]",
                         val_fraction);
  ROUGHLABEL_CHECK_FIELD(train_fraction + val_fraction <= 1.0 + 1e-9, "val_fraction",
                         "at most 1 - train_fraction", val_fraction);
  ROUGHLABEL_CHECK_FIELD(max_block_frames >= 1, "max_block_frames", ">= 1", max_block_frames);
  return Status::Ok();
}

}  // namespace roughlabel::dataset
