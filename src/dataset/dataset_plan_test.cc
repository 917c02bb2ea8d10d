#include "roughlabel/dataset/dataset_plan.h"

#include <gtest/gtest.h>

#include <cmath>

namespace roughlabel::dataset {
namespace {

// Class 0 on 200 px, 1 on 100, 2 on 50 of a 1000 px image: eq. 5.3 weights 0.5, 1, 2, 0.
ClassFrequencies OneImage() {
  ClassFrequencies f(4);
  f.class_pixels = {200, 100, 50, 0};
  f.image_pixels = {1000, 1000, 1000, 0};
  f.images = {1, 1, 1, 0};
  f.total_images = 1;
  return f;
}

// Two sessions of frames 0..3; session 0 at 2.5 m/s (9 km/h), session 1 at 5.3 m/s (19.08
// km/h) except its last frame, which has no speed.
std::vector<PlanFrame> Frames() {
  std::vector<PlanFrame> frames;
  for (int session = 0; session < 2; ++session) {
    for (int i = 0; i < 4; ++i) {
      const double speed = session == 0 ? 2.5 : i == 3 ? std::nan("") : 5.3;
      frames.push_back({session, i, speed, OneImage()});
    }
  }
  return frames;
}

PlanOptions Options() {
  PlanOptions o;
  o.split.max_block_frames = 2;
  return o;
}

TEST(DatasetPlan, SplitsOnSessionSeparatedIndices) {
  const PlanOptions o = Options();
  auto plan = PlanDataset(Frames(), o);
  ASSERT_TRUE(plan.ok()) << plan.status().message();
  // Session 1 starts at 3 + 2 = 5: indices 0..3, 5..8, four blocks of two.
  const std::vector<int64_t> indices = {0, 1, 2, 3, 5, 6, 7, 8};
  auto expected = AssignSplits(indices, o.split);
  ASSERT_TRUE(expected.ok());
  EXPECT_EQ(plan->splits, *expected);
  EXPECT_EQ(plan->split_blocks, 4);
  int total = 0;
  for (int n : plan->split_frames) total += n;
  EXPECT_EQ(total, 8);
  for (size_t k = 0; k < 8; k += 2) EXPECT_EQ(plan->splits[k], plan->splits[k + 1]);
}

TEST(DatasetPlan, BracketsAndFramesWithoutSpeed) {
  auto plan = PlanDataset(Frames(), Options());
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->brackets, (std::vector<int>{0, 0, 0, 0, 1, 1, 1, -1}));
  EXPECT_EQ(plan->frames_without_speed, 1);
  ASSERT_EQ(plan->all_brackets.size(), 4u);
  ASSERT_EQ(plan->bracket_sets.size(), 4u);
  EXPECT_EQ(plan->bracket_sets[0].bracket.name, "00-10kmh");
  EXPECT_EQ(plan->bracket_sets[0].frames, (std::vector<size_t>{0, 1, 2, 3}));
  EXPECT_EQ(plan->bracket_sets[1].frames, (std::vector<size_t>{4, 5, 6}));
  EXPECT_TRUE(plan->bracket_sets[2].frames.empty());
  EXPECT_TRUE(plan->bracket_sets[2].weights.weights.weight.empty());
  int in_first = 0;
  for (int n : plan->bracket_sets[0].split_frames) in_first += n;
  EXPECT_EQ(in_first, 4);
  // Without brackets, or without speeds, no per-bracket sets (the indices are still there).
  PlanOptions o = Options();
  o.brackets = false;
  EXPECT_TRUE(PlanDataset(Frames(), o)->bracket_sets.empty());
  o = Options();
  o.has_speed = false;
  EXPECT_TRUE(PlanDataset(Frames(), o)->bracket_sets.empty());
}

TEST(DatasetPlan, WeightsOverTrainingFramesElseAll) {
  PlanOptions o = Options();
  o.split.train_fraction = 1.0;
  o.split.val_fraction = 0.0;
  auto plan = PlanDataset(Frames(), o);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->weights.computed_over, "8 training frames");
  EXPECT_EQ(plan->weights.frequencies.class_pixels[0], 8 * 200);
  EXPECT_EQ(plan->weights.weights.weight, (std::vector<double>{0.5, 1.0, 2.0, 0.0}));
  EXPECT_EQ(plan->bracket_sets[1].weights.computed_over, "3 training frames");
  o.split.train_fraction = 0.0;
  o.split.val_fraction = 1.0;
  plan = PlanDataset(Frames(), o);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->weights.computed_over, "all 8 frames (no training frame)");
  EXPECT_EQ(plan->weights.weights.weight, (std::vector<double>{0.5, 1.0, 2.0, 0.0}));
}

TEST(DatasetPlan, BadSplitFractionsAreErrors) {
  PlanOptions o = Options();
  o.split.train_fraction = 0.9;
  o.split.val_fraction = 0.5;
  EXPECT_FALSE(PlanDataset(Frames(), o).ok());
}

TEST(DatasetPlan, CheckNamesTheField) {
  PlanOptions o = Options();
  EXPECT_TRUE(o.Check().ok());
  o.num_classes = 0;
  EXPECT_EQ(o.Check().message(), "`num_classes` must be in 1..255 (got 0)");
  o = Options();
  o.split.train_fraction = std::nan("");
  EXPECT_EQ(o.Check().message().substr(0, 23), "`split.train_fraction` ");
}

}  // namespace
}  // namespace roughlabel::dataset
