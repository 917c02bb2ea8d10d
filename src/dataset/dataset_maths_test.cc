// Dataset maths against hand computations: eq. 5.3 weights, split, brackets, crops, patches.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "roughlabel/dataset/class_weights.h"
#include "roughlabel/dataset/crops.h"
#include "roughlabel/dataset/speed_brackets.h"
#include "roughlabel/dataset/split.h"

namespace roughlabel::dataset {
namespace {

cv::Mat Labels(int rows, int cols, std::initializer_list<int> values) {
  cv::Mat m(rows, cols, CV_8UC1);
  auto it = values.begin();
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m.at<uint8_t>(r, c) = static_cast<uint8_t>(*it++);
  return m;
}

TEST(ClassWeightsTest, MedianFrequencyByHand) {
  // Four 2x2 images (4 pixels each), 4 = no information:
  //  A: 0 0 / 0 1   B: 0 4 / 2 2   C: 1 4 / 4 4   D: 3 4 / 4 4
  // class 0: 4 px in A, B -> 4 / 8 = 0.5;  class 1: 2 px in A, C -> 2 / 8 = 0.25
  // class 2: 2 px in B   -> 2 / 4 = 0.5;  class 3: 1 px in D    -> 1 / 4 = 0.25
  // median of {0.25, 0.25, 0.5, 0.5} = 0.375 -> weights 0.75, 1.5, 0.75, 1.5.
  ClassFrequencies f(4);
  ASSERT_TRUE(AddLabelImage(Labels(2, 2, {0, 0, 0, 1}), 4, &f).ok());
  ASSERT_TRUE(AddLabelImage(Labels(2, 2, {0, 4, 2, 2}), 4, &f).ok());
  ASSERT_TRUE(AddLabelImage(Labels(2, 2, {1, 4, 4, 4}), 4, &f).ok());
  ASSERT_TRUE(AddLabelImage(Labels(2, 2, {3, 4, 4, 4}), 4, &f).ok());
  const ClassWeights w = MedianFrequencyWeights(f);
  EXPECT_DOUBLE_EQ(w.frequency[0], 0.5);
  EXPECT_DOUBLE_EQ(w.frequency[1], 0.25);
  EXPECT_DOUBLE_EQ(w.frequency[2], 0.5);
  EXPECT_DOUBLE_EQ(w.frequency[3], 0.25);
  EXPECT_DOUBLE_EQ(w.median_frequency, 0.375);
  EXPECT_DOUBLE_EQ(w.weight[0], 0.75);
  EXPECT_DOUBLE_EQ(w.weight[1], 1.5);
  EXPECT_DOUBLE_EQ(w.weight[2], 0.75);
  EXPECT_DOUBLE_EQ(w.weight[3], 1.5);
  const std::string caffe = CaffeLossParam(w, 4);
  EXPECT_NE(caffe.find("ignore_label: 4"), std::string::npos);
  EXPECT_NE(caffe.find("class_weighting: 1.500000  # class 1"), std::string::npos) << caffe;
}

TEST(ClassWeightsTest, AbsentClassGetsZeroAndOddMedian) {
  // class 0: 3 / 4, class 1: 1 / 4 (same image), class 2: 2 / 4; class 3 absent.
  ClassFrequencies f(4);
  ASSERT_TRUE(AddLabelImage(Labels(2, 2, {0, 0, 0, 1}), 4, &f).ok());
  ASSERT_TRUE(AddLabelImage(Labels(2, 2, {2, 2, 4, 4}), 4, &f).ok());
  const ClassWeights w = MedianFrequencyWeights(f);
  EXPECT_FALSE(w.present[3]);
  EXPECT_DOUBLE_EQ(w.median_frequency, 0.5);
  EXPECT_DOUBLE_EQ(w.weight[0], 0.5 / 0.75);
  EXPECT_DOUBLE_EQ(w.weight[1], 2.0);
  EXPECT_DOUBLE_EQ(w.weight[2], 1.0);
  EXPECT_DOUBLE_EQ(w.weight[3], 0.0);
  EXPECT_FALSE(AddLabelImage(Labels(1, 2, {0, 9}), 4, &f).ok());
}

TEST(SplitTest, KeepsRunsTogetherAndIsReproducible) {
  std::vector<int64_t> indices;
  for (int i = 0; i < 100; ++i) indices.push_back(i);
  for (int i = 200; i < 240; ++i) indices.push_back(i);  // a second run after a gap
  SplitOptions options;
  options.max_block_frames = 10;
  options.seed = 7;
  const auto blocks = MakeSplitBlocks(indices, options);
  ASSERT_EQ(blocks.size(), 14u);
  EXPECT_EQ(blocks[10].front(), 100u);  // the run starting at frame 200 starts a block
  auto a = AssignSplits(indices, options);
  auto b = AssignSplits(indices, options);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(*a, *b);
  std::map<Split, int> count;
  for (const auto& block : blocks) {
    std::set<Split> in_block;
    for (size_t k : block) in_block.insert((*a)[k]);
    EXPECT_EQ(in_block.size(), 1u) << "block starting at frame " << indices[block.front()];
  }
  for (Split s : *a) ++count[s];
  // Targets 84 / 28 / 28 frames, filled in whole blocks of 10.
  EXPECT_NEAR(count[Split::kTrain], 84, 10);
  EXPECT_NEAR(count[Split::kVal], 28, 10);
  EXPECT_NEAR(count[Split::kTest], 28, 10);
  options.seed = 8;
  auto c = AssignSplits(indices, options);
  ASSERT_TRUE(c.ok());
  EXPECT_NE(*a, *c) << "a different seed should give a different split";
}

TEST(SplitTest, FrameModeGivesExactFractions) {
  std::vector<int64_t> indices;
  for (int i = 0; i < 10; ++i) indices.push_back(i);
  SplitOptions options;
  options.keep_runs_together = false;
  auto s = AssignSplits(indices, options);
  ASSERT_TRUE(s.ok());
  std::map<Split, int> count;
  for (Split x : *s) ++count[x];
  EXPECT_EQ(count[Split::kTrain], 6);
  EXPECT_EQ(count[Split::kVal], 2);
  EXPECT_EQ(count[Split::kTest], 2);
  EXPECT_EQ(MakeSplitBlocks(indices, options).size(), 10u);
}

TEST(SplitTest, BadInput) {
  SplitOptions options;
  options.train_fraction = 0.9;
  options.val_fraction = 0.2;
  EXPECT_FALSE(AssignSplits({0, 1}, options).ok());
  EXPECT_FALSE(AssignSplits({3, 2}, SplitOptions()).ok());
}

TEST(SpeedBracketTest, TenAndFiveKmh) {
  SpeedBracketOptions ten;
  const auto brackets = MakeSpeedBrackets(ten);
  ASSERT_EQ(brackets.size(), 4u);
  EXPECT_EQ(brackets[0].name, "00-10kmh");
  EXPECT_EQ(brackets[3].name, "30-40kmh");
  EXPECT_EQ(SpeedBracketIndex(9.0 / 3.6, ten), 0);   // thesis fig. 5.12a, 9 km/h
  EXPECT_EQ(SpeedBracketIndex(5.306, ten), 1);       // fig. 5.14: 19.1 km/h
  EXPECT_EQ(SpeedBracketIndex(10.0 / 3.6, ten), 1);  // boundary goes up
  EXPECT_EQ(SpeedBracketIndex(11.2, ten), 3);        // 40.3 km/h: last bracket
  EXPECT_EQ(SpeedBracketIndex(-3.0, ten), 1);        // reversing: |v| = 10.8 km/h
  EXPECT_EQ(SpeedBracketIndex(std::nan(""), ten), -1);
  SpeedBracketOptions five;
  five.width_kmh = 5;
  ASSERT_EQ(MakeSpeedBrackets(five).size(), 8u);
  EXPECT_EQ(MakeSpeedBrackets(five)[1].name, "05-10kmh");
  EXPECT_EQ(SpeedBracketIndex(5.306, five), 3);  // 19.1 km/h -> 15-20
}

TEST(CropsTest, BottomCentredWindow) {
  auto w = BottomCentredWindow(cv::Size(1024, 544), 726, 300);
  ASSERT_TRUE(w.ok());
  EXPECT_EQ(*w, cv::Rect(149, 244, 726, 300));
  EXPECT_FALSE(BottomCentredWindow(cv::Size(600, 544), 726, 300).ok());
}

TEST(CropsTest, ResizeNearestSamplesPixelCentres) {
  // 4x2 -> 2x1: x' = 0 -> floor(0.5 * 2) = 1, x' = 1 -> floor(1.5 * 2) = 3; y' = 0 -> 1.
  const cv::Mat src = Labels(2, 4, {0, 1, 2, 3, 4, 5, 6, 7});
  const cv::Mat down = ResizeNearest(src, cv::Size(2, 1));
  EXPECT_EQ(down.at<uint8_t>(0, 0), 5);
  EXPECT_EQ(down.at<uint8_t>(0, 1), 7);
  // 2x1 -> 4x1: x' = 0..3 -> floor((x' + 0.5) / 2) = 0, 0, 1, 1.
  const cv::Mat up = ResizeNearest(Labels(1, 2, {3, 9}), cv::Size(4, 1));
  EXPECT_EQ(up.at<uint8_t>(0, 1), 3);
  EXPECT_EQ(up.at<uint8_t>(0, 2), 9);
  cv::Mat rgb(544, 1024, CV_8UC3, cv::Scalar(1, 2, 3));
  const cv::Mat r = ResizeNearest(rgb, cv::Size(480, 360));
  EXPECT_EQ(r.cols, 480);
  EXPECT_EQ(r.rows, 360);
  EXPECT_EQ(r.at<cv::Vec3b>(359, 479), cv::Vec3b(1, 2, 3));
}

TEST(PatchTest, KeepsPatchesAtLeastSixtyPercentLabeled) {
  // 20x12 image, 4x4 patches, centres in an 8x4 region 2 rows above the bottom, stride 4:
  // x0 = (20 - 8) / 2 = 6, rows [6, 10): centres (6, 6) and (10, 6), patches at x 4..7, 8..11,
  // rows 4..7.
  cv::Mat labels(12, 20, CV_8UC1, cv::Scalar(4));
  // First patch: 8 pixels of class 1 and 2 of class 3 = 10 / 16 = 62.5 % labeled, mean 1.4.
  int k = 0;
  for (int r = 4; r < 8; ++r)
    for (int c = 4; c < 8; ++c, ++k)
      if (k < 10) labels.at<uint8_t>(r, c) = k < 8 ? 1 : 3;
  // Second patch: 9 / 16 = 56 % labeled: rejected.
  k = 0;
  for (int r = 4; r < 8; ++r)
    for (int c = 8; c < 12; ++c, ++k)
      if (k < 9) labels.at<uint8_t>(r, c) = 0;
  PatchOptions o;
  o.patch_size_px = 4;
  o.region_width_px = 8;
  o.region_height_px = 4;
  o.bottom_margin_px = 2;
  o.stride_px = 4;
  auto patches = SamplePatches(labels, o);
  ASSERT_TRUE(patches.ok()) << patches.status().message();
  ASSERT_EQ(patches->size(), 1u);
  const Patch& p = (*patches)[0];
  EXPECT_EQ(p.centre_x, 6);
  EXPECT_EQ(p.centre_y, 6);
  EXPECT_EQ(p.rect, cv::Rect(4, 4, 4, 4));
  EXPECT_EQ(p.labeled_pixels, 10);
  EXPECT_DOUBLE_EQ(p.labeled_fraction, 0.625);
  EXPECT_DOUBLE_EQ(p.mean_label, 1.4);
  o.region_width_px = 40;
  EXPECT_FALSE(SamplePatches(labels, o).ok());
}

TEST(PatchTest, ThesisRegionFitsTheCameraImage) {
  cv::Mat labels(544, 1024, CV_8UC1, cv::Scalar(2));
  auto patches = SamplePatches(labels, PatchOptions());
  ASSERT_TRUE(patches.ok()) << patches.status().message();
  // Centres on a 32 px grid: ceil(268 / 32) = 9 rows x ceil(724 / 32) = 23 columns.
  EXPECT_EQ(patches->size(), 9u * 23u);
  EXPECT_EQ(patches->front().centre_y, 544 - 32 - 268);
  EXPECT_EQ(patches->front().centre_x, 150);
  EXPECT_DOUBLE_EQ(patches->front().mean_label, 2.0);
}

}  // namespace
}  // namespace roughlabel::dataset
