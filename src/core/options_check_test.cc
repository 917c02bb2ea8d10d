#include "roughlabel/core/options_check.h"

#include <gtest/gtest.h>

#include <limits>
#include <thread>

namespace roughlabel {
namespace {

Status CheckRadius(double radius_m) {
  ROUGHLABEL_CHECK_FIELD(Positive(radius_m), "radius_m", "> 0", radius_m);
  return Status::Ok();
}

TEST(OptionsCheck, FieldErrorNamesTheFieldAndTheValue) {
  EXPECT_TRUE(CheckRadius(0.2).ok());
  EXPECT_EQ(CheckRadius(-1).message(), "`radius_m` must be > 0 (got -1)");
  EXPECT_FALSE(CheckRadius(std::numeric_limits<double>::quiet_NaN()).ok());
  EXPECT_FALSE(CheckRadius(std::numeric_limits<double>::infinity()).ok());
}

TEST(OptionsCheck, InFieldPrefixesTheFieldPath) {
  EXPECT_EQ(InField("solver", CheckRadius(-1)).message(), "`solver.radius_m` must be > 0 (got -1)");
  EXPECT_EQ(InField("a", InField("b", CheckRadius(0))).message(),
            "`a.b.radius_m` must be > 0 (got 0)");
  EXPECT_EQ(InField("a", Status::Error("plain")).message(), "a: plain");
  EXPECT_EQ(InField("s", Status::Error("`x` needs `y` (got 1)")).message(),
            "`s.x` needs `s.y` (got 1)");
  EXPECT_TRUE(InField("a", Status::Ok()).ok());
}

TEST(OptionsCheck, AllInRangeRefusesNanInfAndHugeValues) {
  const auto check = [](double v) {
    return AllInRange({{"a_m", 1.0, 0.0, 10.0, "m"}, {"speed_mps", v, 0.0, 20.0, "m/s", true}});
  };
  EXPECT_TRUE(check(20.0).ok());
  EXPECT_EQ(check(0.0).message(), "`speed_mps` must be in (0, 20] m/s (got 0)");
  EXPECT_EQ(check(1e300).message(), "`speed_mps` must be in (0, 20] m/s (got 1e+300)");
  EXPECT_FALSE(check(std::numeric_limits<double>::quiet_NaN()).ok());
  EXPECT_FALSE(check(std::numeric_limits<double>::infinity()).ok());
  EXPECT_FALSE(check(-std::numeric_limits<double>::infinity()).ok());
  EXPECT_EQ(AllInRange({{"k", -1.0, 0.0, 3.0, ""}}).message(), "`k` must be in [0, 3] (got -1)");
}

TEST(OptionsCheck, RangeHelpersRefuseNan) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(Positive(nan));
  EXPECT_FALSE(NonNegative(nan));
  EXPECT_FALSE(InRange(nan, -1.0, 1.0));
  EXPECT_FALSE(Positive(std::numeric_limits<double>::infinity()));
}

TEST(OptionsCheck, ResolveThreads) {
  EXPECT_EQ(ResolveThreads(3), 3);
  EXPECT_EQ(ResolveThreads(100000), kMaxThreads);
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  EXPECT_EQ(ResolveThreads(0), std::min(cores, kMaxThreads));
  EXPECT_EQ(ResolveThreads(-2), std::min(cores, kMaxThreads));
}

}  // namespace
}  // namespace roughlabel
