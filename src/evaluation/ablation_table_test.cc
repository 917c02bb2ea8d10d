#include "roughlabel/evaluation/ablation_table.h"

#include <gtest/gtest.h>

#include <cmath>

namespace roughlabel::evaluation {
namespace {

TEST(SummarizeAblation, MeanSampleSdAndBest) {
  // a: {0.6, 0.8} -> mean 0.7, sd sqrt(((-0.1)^2 + 0.1^2) / 1) = 0.1414...; b: {0.9} -> 0.9, 0.
  const std::vector<AblationValue> values = {
      {"s1", "a", "acc", 0.6},         {"s2", "a", "acc", 0.8},
      {"s1", "b", "acc", 0.9},         {"s1", "a", "err", 2.0},
      {"s1", "b", "err", 1.0},         {"s1", "zz", "acc", 5.0},  // unlisted variant
      {"s1", "a", "nan", std::nan("")}};
  const AblationTable t = SummarizeAblation(
      values, {"a", "b"},
      {{"acc", Better::kHigher, ""}, {"err", Better::kLower, ""}, {"nan", Better::kHigher, ""}});
  ASSERT_EQ(t.metrics.size(), 2u);  // "nan" has no finite value
  const AblationCell a = t.Cell("a", "acc");
  EXPECT_EQ(a.n, 2);
  EXPECT_NEAR(a.mean, 0.7, 1e-12);
  EXPECT_NEAR(a.sd, std::sqrt(0.02), 1e-12);
  EXPECT_FALSE(a.best);
  EXPECT_TRUE(t.Cell("b", "acc").best);
  EXPECT_EQ(t.Cell("b", "acc").sd, 0.0);
  EXPECT_TRUE(t.Cell("b", "err").best);  // lower is better
  EXPECT_FALSE(t.Cell("a", "err").best);
  EXPECT_EQ(t.Cell("zz", "acc").n, 0);
}

TEST(SummarizeAblation, FirstOfEqualIsBestNeitherAndAllEqualHaveNone) {
  const AblationTable t = SummarizeAblation(
      {{"s", "a", "m", 2.0},
       {"s", "b", "m", 2.0},
       {"s", "c", "m", 1.0},
       {"s", "a", "x", 3.0},
       {"s", "a", "same", 5.0},
       {"s", "b", "same", 5.0}},
      {"a", "b", "c"},
      {{"m", Better::kHigher, ""}, {"x", Better::kNeither, ""}, {"same", Better::kHigher, ""}});
  EXPECT_TRUE(t.Cell("a", "m").best);
  EXPECT_FALSE(t.Cell("b", "m").best);
  EXPECT_FALSE(t.Cell("a", "x").best);
  EXPECT_FALSE(t.Cell("a", "same").best);  // all equal: no best
  EXPECT_FALSE(t.Cell("b", "same").best);
}

}  // namespace
}  // namespace roughlabel::evaluation
