#include "roughlabel/dataset/dataset_plan.h"

#include "roughlabel/core/options_check.h"

namespace roughlabel::dataset {
namespace {

// Frame indices made increasing over the sessions: each session starts 2 past the last index
// of the one before, so that no run of consecutive indices crosses a session boundary.
std::vector<int64_t> SplitIndices(const std::vector<PlanFrame>& frames) {
  std::vector<int64_t> indices;
  int64_t offset = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    if (k > 0 && frames[k].session != frames[k - 1].session) offset = indices.back() + 2;
    indices.push_back(offset + frames[k].index);
  }
  return indices;
}

WeightsPlan WeightsOver(const std::vector<PlanFrame>& frames, const std::vector<Split>& splits,
                        const std::vector<size_t>& set, int num_classes) {
  WeightsPlan w;
  w.frequencies = ClassFrequencies(num_classes);
  int train = 0;
  for (size_t k : set) {
    if (splits[k] != Split::kTrain) continue;
    AddFrequencies(frames[k].frequencies, &w.frequencies);
    ++train;
  }
  w.computed_over = std::to_string(train) + " training frames";
  if (train == 0) {
    for (size_t k : set) AddFrequencies(frames[k].frequencies, &w.frequencies);
    w.computed_over = "all " + std::to_string(set.size()) + " frames (no training frame)";
  }
  w.weights = MedianFrequencyWeights(w.frequencies);
  return w;
}

}  // namespace

void AddFrequencies(const ClassFrequencies& from, ClassFrequencies* to) {
  for (int c = 0; c < to->num_classes; ++c) {
    to->class_pixels[c] += from.class_pixels[c];
    to->image_pixels[c] += from.image_pixels[c];
    to->images[c] += from.images[c];
  }
  to->total_images += from.total_images;
}

Status PlanOptions::Check() const {
  ROUGHLABEL_CHECK_FIELD(InRange(num_classes, 1, 255), "num_classes", "in 1..255", num_classes);
  ROUGHLABEL_RETURN_IF_ERROR(InField("split", split.Check()));
  return InField("bracket_options", bracket_options.Check());
}

StatusOr<DatasetPlan> PlanDataset(const std::vector<PlanFrame>& frames,
                                  const PlanOptions& options) {
  DatasetPlan plan;
  const std::vector<int64_t> indices = SplitIndices(frames);
  ROUGHLABEL_ASSIGN_OR_RETURN(plan.splits, AssignSplits(indices, options.split));
  plan.split_blocks = static_cast<int>(MakeSplitBlocks(indices, options.split).size());
  std::vector<size_t> all(frames.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    all[k] = k;
    ++plan.split_frames[static_cast<int>(plan.splits[k])];
    plan.brackets.push_back(SpeedBracketIndex(frames[k].speed_mps, options.bracket_options));
    if (plan.brackets.back() < 0) ++plan.frames_without_speed;
  }
  plan.weights = WeightsOver(frames, plan.splits, all, options.num_classes);
  plan.all_brackets = MakeSpeedBrackets(options.bracket_options);
  if (!options.brackets || !options.has_speed) return plan;
  for (size_t b = 0; b < plan.all_brackets.size(); ++b) {
    BracketPlan set;
    set.bracket = plan.all_brackets[b];
    for (size_t k = 0; k < frames.size(); ++k) {
      if (plan.brackets[k] != static_cast<int>(b)) continue;
      set.frames.push_back(k);
      ++set.split_frames[static_cast<int>(plan.splits[k])];
    }
    if (!set.frames.empty()) {
      set.weights = WeightsOver(frames, plan.splits, set.frames, options.num_classes);
    }
    plan.bracket_sets.push_back(std::move(set));
  }
  return plan;
}

}  // namespace roughlabel::dataset
