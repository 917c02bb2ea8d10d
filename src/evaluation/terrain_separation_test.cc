#include "roughlabel/evaluation/terrain_separation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace roughlabel::evaluation {
namespace {

TEST(TerrainEta2, HandWorkedValue) {
  // y = log10 m: grass {0, 2} (mean 1), rocks {2, 4} (mean 3); overall mean 2.
  // total = 4 + 0 + 0 + 4 = 8; within = (1 + 1) + (1 + 1) = 4; eta^2 = 1 - 4 / 8 = 0.5.
  const std::vector<TerrainSample> s = {
      {"grass", 1.0}, {"grass", 100.0}, {"rocks", 100.0}, {"rocks", 10000.0}};
  ASSERT_TRUE(TerrainEta2(s).has_value());
  EXPECT_NEAR(*TerrainEta2(s), 0.5, 1e-12);
}

TEST(TerrainEta2, PerfectSeparationIsOne) {
  const std::vector<TerrainSample> s = {{"a", 0.1}, {"a", 0.1}, {"b", 1.0}, {"b", 1.0}};
  EXPECT_NEAR(*TerrainEta2(s), 1.0, 1e-12);
}

TEST(TerrainEta2, SkipsNonPositiveAndNonFinite) {
  // Without the skipped samples: the hand-worked case above.
  std::vector<TerrainSample> s = {
      {"grass", 1.0}, {"grass", 100.0}, {"rocks", 100.0}, {"rocks", 10000.0}};
  s.push_back({"grass", 0.0});
  s.push_back({"rocks", -1.0});
  s.push_back({"rocks", std::nan("")});
  EXPECT_NEAR(*TerrainEta2(s), 0.5, 1e-12);
}

TEST(TerrainEta2, UndefinedCases) {
  EXPECT_FALSE(TerrainEta2({}).has_value());
  EXPECT_FALSE(TerrainEta2({{"a", 1.0}, {"a", 2.0}}).has_value());  // one terrain
  EXPECT_FALSE(TerrainEta2({{"a", 1.0}, {"b", 1.0}}).has_value());  // no variance
}

}  // namespace
}  // namespace roughlabel::evaluation
