// CalibrateSessionOptions::Check: the front end's options by their field paths.
#include "roughlabel/pipeline/calibrate_session.h"

#include <gtest/gtest.h>

#include <limits>

namespace roughlabel::pipeline {
namespace {

TEST(CalibrateSessionOptionsTest, CheckNamesTheFieldPath) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(CalibrateSessionOptions().Check().ok());
  CalibrateSessionOptions o;
  o.features.window_px = 1;
  EXPECT_EQ(o.Check().message(), "`features.window_px` must be >= 3 (got 1)");
  o = CalibrateSessionOptions();
  o.features.affine.max_scale = nan;
  EXPECT_EQ(o.Check().message(), "`features.affine.max_scale` must be > 1 (got nan)");
  o = CalibrateSessionOptions();
  o.keyframes.min_distance_m = -1;
  EXPECT_EQ(o.Check().message(), "`keyframes.min_distance_m` must be >= 0 (got -1)");
  o = CalibrateSessionOptions();
  o.search.max_offset_s = nan;
  EXPECT_EQ(o.Check().message(), "`search.max_offset_s` must be >= min_offset_s (got nan)");
  o = CalibrateSessionOptions();
  o.ground.min_inlier_fraction = nan;
  EXPECT_EQ(o.Check().message(), "`ground.min_inlier_fraction` must be in [0, 1] (got nan)");
  o = CalibrateSessionOptions();
  o.min_duration_s = nan;
  EXPECT_EQ(o.Check().message(), "`min_duration_s` must be >= 0 (got nan)");
  o = CalibrateSessionOptions();
  o.max_frames = -3;
  EXPECT_EQ(o.Check().message(), "`max_frames` must be >= 0 (0 = all) (got -3)");
}

}  // namespace
}  // namespace roughlabel::pipeline
