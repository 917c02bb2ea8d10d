// CalibrateSessionOptions::Check: the front end's and the solver's options by their field
// paths.
#include "roughlabel/pipeline/calibrate_session.h"

#include <gtest/gtest.h>

#include <limits>

namespace roughlabel::pipeline {
namespace {

TEST(CalibrateSessionOptionsTest, CheckNamesTheFieldPath) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CalibrateSessionOptions o;
  o.bag_path = "b.bag";
  o.rig_path = "r.yaml";
  o.out_path = "c.yaml";
  const CalibrateSessionOptions good = o;
  EXPECT_TRUE(good.Check().ok());
  o.front_end.features.window_px = 1;
  EXPECT_EQ(o.Check().message(), "`front_end.features.window_px` must be in 3..255 px (got 1)");
  o = good;
  o.front_end.features.affine.max_scale = nan;
  EXPECT_EQ(o.Check().message(),
            "`front_end.features.affine.max_scale` must be in (1, 100] (got nan)");
  o = good;
  o.front_end.keyframes.min_distance_m = -1;
  EXPECT_EQ(o.Check().message(),
            "`front_end.keyframes.min_distance_m` must be in [0, 10000] m (got -1)");
  o = good;
  o.front_end.search.max_offset_s = nan;
  EXPECT_EQ(o.Check().message(),
            "`front_end.search.max_offset_s` must be in [min_offset_s, 3600] s (got nan)");
  o = good;
  o.front_end.ground.min_inlier_fraction = nan;
  EXPECT_EQ(o.Check().message(),
            "`front_end.ground.min_inlier_fraction` must be in [0, 1] (got nan)");
  o = good;
  o.front_end.min_duration_s = nan;
  EXPECT_EQ(o.Check().message(), "`front_end.min_duration_s` must be in [0, 86400] s (got nan)");
  o = good;
  o.front_end.max_frames = -3;
  EXPECT_EQ(o.Check().message(), "`front_end.max_frames` must be >= 0 (0 = all) (got -3)");
  o = good;
  o.solver.pixel_sigma_px = 0;
  EXPECT_EQ(o.Check().message().substr(0, 25), "`solver.pixel_sigma_px` m");
  o = good;
  o.out_path.clear();
  EXPECT_FALSE(o.Check().ok());
}

}  // namespace
}  // namespace roughlabel::pipeline
