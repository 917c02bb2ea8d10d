// Check() of the pipeline options and of the module options they hold: every bad value is
// refused with a message naming the field path.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "roughlabel/pipeline/build_dataset.h"
#include "roughlabel/pipeline/demo.h"
#include "roughlabel/pipeline/evaluate_dirs.h"
#include "roughlabel/pipeline/label_session.h"
#include "roughlabel/pipeline/roughness_file.h"
#include "roughlabel/pointcloud/roughness.h"

namespace roughlabel::pipeline {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// The message of `status`, which must be an error.
std::string Message(const Status& status) {
  EXPECT_FALSE(status.ok());
  return status.message();
}

TEST(LabelOptionsCheck, DefaultsPass) {
  EXPECT_TRUE(LabelOptions().Check().ok());
  LabelOptions o;
  o.p2p = true;
  EXPECT_TRUE(o.Check().ok());
}

TEST(LabelOptionsCheck, AnUnknownP2PModeIsRefusedEvenWithoutP2P) {
  LabelOptions o;
  o.p2p_mode = "median";
  EXPECT_EQ(Message(o.Check()),
            "`p2p_mode`: unknown point-to-plane mode 'median': use abs, max or mean");
}

TEST(LabelOptionsCheck, NestedFieldsAreNamed) {
  LabelOptions o;
  o.labeler.start_width_px = 0;
  EXPECT_EQ(Message(o.Check()), "`labeler.start_width_px` must be in 1..65536 px (got 0)");
  o = LabelOptions();
  o.labeler.shrink_px_per_point = -1;
  EXPECT_EQ(Message(o.Check()), "`labeler.shrink_px_per_point` must be in 0..65536 px (got -1)");
  o = LabelOptions();
  o.metric.window_samples = -5;
  EXPECT_NE(Message(o.Check()).find("`metric.window_samples`"), std::string::npos);
  o = LabelOptions();
  o.metric.gaussian_sigma_samples = kNaN;
  EXPECT_NE(Message(o.Check()).find("`metric.gaussian_sigma_samples`"), std::string::npos);
  o = LabelOptions();
  o.sync.max_gap_s = -0.1;
  EXPECT_EQ(Message(o.Check()), "`sync.max_gap_s` must be in [0, 60] s (got -0.1)");
  o = LabelOptions();
  o.sync.camera_rate_hz = 0;
  EXPECT_NE(Message(o.Check()).find("`sync.camera_rate_hz`"), std::string::npos);
  o = LabelOptions();
  o.sync.imu_rate_hz = kInf;
  EXPECT_NE(Message(o.Check()).find("`sync.imu_rate_hz`"), std::string::npos);
  o = LabelOptions();
  o.projection.max_lookahead_s = kNaN;
  EXPECT_NE(Message(o.Check()).find("`projection.max_lookahead_s`"), std::string::npos);
}

TEST(LabelOptionsCheck, OwnFields) {
  LabelOptions o;
  o.min_speed_mps = kNaN;
  EXPECT_NE(Message(o.Check()).find("`min_speed_mps`"), std::string::npos);
  o = LabelOptions();
  o.min_speed_mps = -1;
  EXPECT_NE(Message(o.Check()).find("`min_speed_mps`"), std::string::npos);
  o = LabelOptions();
  o.time_offset_override_s = kInf;
  EXPECT_NE(Message(o.Check()).find("`time_offset_override_s`"), std::string::npos);
  o = LabelOptions();
  o.overlay_format = "gif";
  EXPECT_EQ(Message(o.Check()), "`overlay_format` must be jpg or png (got 'gif')");
  o = LabelOptions();
  o.threads = -1;
  EXPECT_NE(Message(o.Check()).find("`threads`"), std::string::npos);
  o = LabelOptions();
  o.max_frames = -1;
  EXPECT_NE(Message(o.Check()).find("`max_frames`"), std::string::npos);
  // The point-to-plane radius is checked without p2p too (a typo either way).
  o = LabelOptions();
  o.p2p_radius_m = kNaN;
  EXPECT_NE(Message(o.Check()).find("`p2p_radius_m`"), std::string::npos);
  o.p2p = true;
  EXPECT_NE(Message(o.Check()).find("`p2p_radius_m`"), std::string::npos);
}

// 1e300 (or 2^31 - 1) in a flag: refused with the field's range, not run.
TEST(LabelOptionsCheck, HugeValuesAreRefused) {
  const auto message = [](auto mutate) {
    LabelOptions o;
    mutate(o);
    return Message(o.Check());
  };
  EXPECT_EQ(message([](LabelOptions& o) { o.p2p_radius_m = 1e300; }),
            "`p2p_radius_m` must be in (0, 10] m (got 1e+300)");
  EXPECT_EQ(message([](LabelOptions& o) { o.min_speed_mps = 1e300; }),
            "`min_speed_mps` must be in [0, 100] m/s (got 1e+300)");
  EXPECT_EQ(message([](LabelOptions& o) { o.sync.max_gap_s = 1e300; }),
            "`sync.max_gap_s` must be in [0, 60] s (got 1e+300)");
  EXPECT_EQ(message([](LabelOptions& o) { o.sync.imu_rate_hz = 1e300; }),
            "`sync.imu_rate_hz` must be in (0, 10000] Hz (got 1e+300)");
  EXPECT_EQ(message([](LabelOptions& o) { o.projection.max_lookahead_s = 1e300; }),
            "`projection.max_lookahead_s` must be in [0, 86400] s (0 = all) (got 1e+300)");
  EXPECT_EQ(message([](LabelOptions& o) { o.metric.window_samples = 2147483647; }),
            "`metric.window_samples` must be in 1..1000000 samples (or 0 for the filter's "
            "default) (got 2147483647)");
  EXPECT_EQ(message([](LabelOptions& o) { o.metric.gaussian_sigma_samples = 1e300; }),
            "`metric.gaussian_sigma_samples` must be in (0, 1e6] samples (or 0 for window / 5) "
            "(got 1e+300)");
  EXPECT_EQ(message([](LabelOptions& o) { o.labeler.start_width_px = 100000; }),
            "`labeler.start_width_px` must be in 1..65536 px (got 100000)");
  EXPECT_EQ(message([](LabelOptions& o) { o.labeler.max_label_rows = -1; }),
            "`labeler.max_label_rows` must be >= 0 (0 = all) (got -1)");
  EXPECT_EQ(message([](LabelOptions& o) { o.time_offset_override_s = 1e300; }),
            "`time_offset_override_s` must be in [-86400, 86400] s (got 1e+300)");
}

TEST(LabelOptionsCheck, RoughnessOptions) {
  EXPECT_TRUE(pointcloud::RoughnessOptions().Check().ok());
  pointcloud::RoughnessOptions r;
  r.radius_m = 0;
  EXPECT_EQ(Message(r.Check()), "`radius_m` must be in (0, 100] m (got 0)");
  r.radius_m = 1e300;
  EXPECT_EQ(Message(r.Check()), "`radius_m` must be in (0, 100] m (got 1e+300)");
  r.radius_m = kNaN;
  EXPECT_FALSE(r.Check().ok());
  r = pointcloud::RoughnessOptions();
  r.num_threads = -2;
  EXPECT_NE(Message(r.Check()).find("`num_threads`"), std::string::npos);
}

TEST(DatasetOptionsCheck, DefaultsPassAndBadValuesAreNamed) {
  EXPECT_TRUE(DatasetOptions().Check().ok());
  DatasetOptions o;
  o.num_classes = 0;
  EXPECT_EQ(Message(o.Check()), "`num_classes` must be in 1..65535 (got 0)");
  o = DatasetOptions();
  o.ignore_value = -2;
  EXPECT_NE(Message(o.Check()).find("`ignore_value`"), std::string::npos);
  o = DatasetOptions();
  o.split.train_fraction = kNaN;
  EXPECT_NE(Message(o.Check()).find("`split.train_fraction`"), std::string::npos);
  o = DatasetOptions();
  o.split.val_fraction = 0.5;  // 0.6 + 0.5 > 1
  EXPECT_NE(Message(o.Check()).find("`split.val_fraction`"), std::string::npos);
  o = DatasetOptions();
  o.split.max_block_frames = 0;
  EXPECT_NE(Message(o.Check()).find("`split.max_block_frames`"), std::string::npos);
  o = DatasetOptions();
  o.brackets.width_kmh = 0;
  EXPECT_EQ(Message(o.Check()), "`brackets.width_kmh` must be in (0, 1000] km/h (got 0)");
  o.brackets.width_kmh = kNaN;
  EXPECT_EQ(Message(o.Check()), "`brackets.width_kmh` must be in (0, 1000] km/h (got nan)");
  o.brackets.width_kmh = 1e-300;  // 1e302 brackets
  EXPECT_EQ(Message(o.Check()),
            "`brackets.width_kmh` must be at least max_kmh / 1000 (at most 1000 brackets) (got "
            "1e-300)");
  o = DatasetOptions();
  o.brackets.max_kmh = 1e300;
  EXPECT_EQ(Message(o.Check()), "`brackets.max_kmh` must be in (0, 1000] km/h (got 1e+300)");
  o = DatasetOptions();
  o.brackets.max_kmh = kInf;
  EXPECT_NE(Message(o.Check()).find("`brackets.max_kmh`"), std::string::npos);
  o = DatasetOptions();
  o.resized_size.width = 0;
  EXPECT_NE(Message(o.Check()).find("`resized_size.width`"), std::string::npos);
  o.write_resized = false;  // checked even when not written (a typo either way)
  EXPECT_NE(Message(o.Check()).find("`resized_size.width`"), std::string::npos);
  o = DatasetOptions();
  o.resized_size.width = 20000;  // a resize of every frame to 20000 px ran for hours
  EXPECT_EQ(Message(o.Check()), "`resized_size.width` must be in 1..8192 px (got 20000)");
  o = DatasetOptions();
  o.subimage_width_px = 100000;
  EXPECT_EQ(Message(o.Check()), "`subimage_width_px` must be in 1..8192 px (got 100000)");
  o = DatasetOptions();
  o.patches.patch_size_px = 100000;
  EXPECT_EQ(Message(o.Check()), "`patches.patch_size_px` must be in 1..8192 px (got 100000)");
  o.write_patches = false;
  EXPECT_FALSE(o.Check().ok());
  o = DatasetOptions();
  o.subimage_height_px = -3;
  EXPECT_NE(Message(o.Check()).find("`subimage_height_px`"), std::string::npos);
  o = DatasetOptions();
  o.patches.stride_px = 0;
  EXPECT_EQ(Message(o.Check()), "`patches.stride_px` must be in 1..8192 px (got 0)");
  o = DatasetOptions();
  o.patches.min_labeled_fraction = kNaN;
  EXPECT_NE(Message(o.Check()).find("`patches.min_labeled_fraction`"), std::string::npos);
  o = DatasetOptions();
  o.patches.bottom_margin_px = -1;
  EXPECT_NE(Message(o.Check()).find("`patches.bottom_margin_px`"), std::string::npos);
}

TEST(EvaluateOptionsCheck, ConfusionFieldsAreNamed) {
  EXPECT_TRUE(EvaluateOptions().Check().ok());
  EvaluateOptions o;
  o.confusion.num_classes = 70000;
  EXPECT_EQ(Message(o.Check()), "`confusion.num_classes` must be in 1..65535 (got 70000)");
  o = EvaluateOptions();
  o.confusion.ignore_value = -7;
  EXPECT_NE(Message(o.Check()).find("`confusion.ignore_value`"), std::string::npos);
  // Evaluate refuses them before reading a file.
  auto r = EvaluateDirectories(o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("`confusion.ignore_value`"), std::string::npos);
}

}  // namespace
}  // namespace roughlabel::pipeline

namespace roughlabel::pipeline {
namespace {

TEST(RoughnessFileAndDemoOptionsTest, CheckNamesTheField) {
  RoughnessFileOptions r;
  EXPECT_EQ(r.Check().message(), "no input cloud: pass `input_path` FILE");
  r.input_path = "in.xyz";
  r.output_path = "out.asc";
  EXPECT_TRUE(r.Check().ok());
  r.roughness.radius_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(r.Check().message(), "`roughness.radius_m` must be in (0, 100] m (got nan)");
  DemoOptions d;
  EXPECT_TRUE(d.Check().ok());
  d.duration_s = 5;
  EXPECT_EQ(d.Check().message(), "`duration_s` must be in [8, 3600] s (got 5)");
  d = DemoOptions();
  d.threads = 0;
  EXPECT_FALSE(d.Check().ok());
}

}  // namespace
}  // namespace roughlabel::pipeline
