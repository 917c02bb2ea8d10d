// Front end (KLT tracking, depth sampling, relative pose), coarse time-offset search,
// keyframes and the ground-plane fit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>

#include "roughlabel/calibration/features.h"
#include "roughlabel/calibration/ground_plane.h"
#include "roughlabel/calibration/keyframes.h"
#include "roughlabel/calibration/synthetic.h"
#include "roughlabel/calibration/time_offset_search.h"
#include "test_texture.h"

namespace roughlabel::calibration {
namespace {

cv::Mat Texture(int w, int h, uint64_t seed) {
  cv::Mat rgb;
  cv::cvtColor(testing::RandomGreyTexture(w, h, seed), rgb, cv::COLOR_GRAY2RGB);
  return rgb;
}

TEST(FeatureTrackerTest, TracksAShiftAndKeepsTrackIds) {
  const cv::Mat a = Texture(640, 480, 3);
  cv::Mat b;
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 3.0, 0, 1, 2.0);
  cv::warpAffine(a, b, shift, a.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  cv::Mat depth(a.size(), CV_32FC1, cv::Scalar(5.0f));
  FeatureTracker tracker;
  const TrackedFrame fa = tracker.Process(a, depth, 0.0, 0);
  ASSERT_GT(fa.points.size(), 100u);
  const TrackedFrame fb = tracker.Process(b, depth, 0.1, 1);
  int matched = 0;
  for (const FeaturePoint& q : fb.points) {
    for (const FeaturePoint& p : fa.points) {
      if (p.track_id != q.track_id) continue;
      ++matched;
      EXPECT_NEAR(q.pixel.x() - p.pixel.x(), 3.0, 0.2);
      EXPECT_NEAR(q.pixel.y() - p.pixel.y(), 2.0, 0.2);
      EXPECT_NEAR(q.depth_m, 5.0, 1e-6);
    }
  }
  EXPECT_GT(matched, 0.8 * fa.points.size());
  EXPECT_EQ(tracker.stats().frames, 2);
}

// Mean distance of the tracked positions after a zoom sequence from where the first frame's
// corners truly went: frame k is the first scaled by 1.03^k about (300, 200) and shifted.
double ZoomTrackError(bool affine) {
  const cv::Mat a = Texture(640, 480, 5);
  FeatureTrackerOptions o;
  o.affine_refinement = affine;
  FeatureTracker tracker(o);
  const TrackedFrame first = tracker.Process(a, cv::Mat(), 0.0, 0);
  TrackedFrame last;
  const int n = 8;
  double s = 1.0;
  Eigen::Vector2d t(0, 0);
  for (int k = 1; k <= n; ++k) {
    s *= 1.03;
    t += Eigen::Vector2d(0.7, 1.1);
    const cv::Mat warp =
        (cv::Mat_<double>(2, 3) << s, 0, 300 * (1 - s) + t.x(), 0, s, 200 * (1 - s) + t.y());
    cv::Mat b;
    cv::warpAffine(a, b, warp, a.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
    last = tracker.Process(b, cv::Mat(), 0.1 * k, k);
  }
  double sum = 0.0;
  int count = 0;
  for (const FeaturePoint& p : first.points) {
    for (const FeaturePoint& q : last.points) {
      if (q.track_id != p.track_id) continue;
      const Eigen::Vector2d truth =
          s * (p.pixel - Eigen::Vector2d(300, 200)) + Eigen::Vector2d(300, 200) + t;
      sum += (q.pixel - truth).norm();
      ++count;
    }
  }
  EXPECT_GT(count, 50) << (affine ? "affine" : "translation-only");
  return sum / std::max(count, 1);
}

TEST(FeatureTrackerTest, AffineRefinementRemovesTheDriftOfAnExpandingPatch) {
  const double klt = ZoomTrackError(false), affine = ZoomTrackError(true);
  // The image grows by 27 % over 8 frames, as a ground patch does when driven towards.
  EXPECT_LT(affine, 0.1);
  EXPECT_LT(affine, 0.5 * klt) << "affine " << affine << " px, KLT " << klt << " px";
}

TEST(FeatureTrackerTest, DepthIsNanWhereInvalidOrInconsistent) {
  cv::Mat depth(20, 20, CV_32FC1, cv::Scalar(4.0f));
  depth.at<float>(10, 10) = std::numeric_limits<float>::quiet_NaN();
  depth.at<float>(5, 6) = 8.0f;  // a depth edge next to (5, 5)
  EXPECT_TRUE(std::isnan(SampleDepth(depth, {10, 10}, 0.03, 40)));
  EXPECT_TRUE(std::isnan(SampleDepth(depth, {11, 11}, 0.03, 40)));
  EXPECT_TRUE(std::isnan(SampleDepth(depth, {5, 5}, 0.03, 40)));
  EXPECT_DOUBLE_EQ(SampleDepth(depth, {15, 15}, 0.03, 40), 4.0);
  EXPECT_TRUE(std::isnan(SampleDepth(depth, {15, 15}, 0.03, 3.0)));  // beyond max range
  EXPECT_TRUE(std::isnan(SampleDepth(cv::Mat(), {15, 15}, 0.03, 40)));
}

TEST(RelativePoseTest, RobotYawIncrementHasTheRobotSign) {
  // The robot turns left (+ψ about z): robot_b_from_robot_a rotation = Rz(-ψ).
  const double psi = 0.07;
  const Eigen::Isometry3d cfr = SyntheticCamFromRobot();
  const Eigen::Matrix3d rb_from_ra = Eigen::AngleAxisd(-psi, Eigen::Vector3d::UnitZ()).matrix();
  const Eigen::Matrix3d cb_from_ca = cfr.linear() * rb_from_ra * cfr.linear().transpose();
  EXPECT_NEAR(RobotYawIncrement(cb_from_ca, cfr.linear().transpose()), psi, 1e-12);
}

TEST(RelativePoseTest, PnpRecoversTheCameraMotionOfSyntheticFrames) {
  SyntheticOptions so;
  so.duration_s = 4;
  const SyntheticSession s = MakeSyntheticSession(so);
  TrackedFrame a, b;
  for (size_t t = 0; t < s.problem.tracks.size(); ++t) {
    for (const TrackObservation& o : s.problem.tracks[t].observations) {
      TrackedFrame* f = o.keyframe == 5 ? &a : (o.keyframe == 6 ? &b : nullptr);
      if (f) f->points.push_back({static_cast<int64_t>(t), o.pixel, o.depth_m});
    }
  }
  Eigen::Isometry3d rel;
  int inliers = 0;
  ASSERT_TRUE(RelativeCameraPose(a, b, s.problem.camera, &rel, &inliers));
  const PathSample pa = s.truth_poses_at_keyframes[5], pb = s.truth_poses_at_keyframes[6];
  const double yaw = RobotYawIncrement(rel.rotation(), s.truth.cam_from_robot.inverse().rotation());
  EXPECT_NEAR(yaw, pb.theta_rad - pa.theta_rad, 1e-4);
}

std::vector<MotionSample> Wiggle(bool turns) {
  std::vector<MotionSample> m;
  for (int i = 0; i < 4000; ++i) {
    const double t = i * 0.005;
    m.push_back({t, 5.0, turns ? 0.3 * std::sin(0.9 * t) + 0.1 * std::sin(2.3 * t) : 0.0});
  }
  return m;
}

TEST(TimeOffsetSearchTest, FindsTheOffsetFromImageYawIncrements) {
  const DeadReckoningTable dr(Wiggle(true));
  const double truth = 0.043;
  std::vector<ImageYawIncrement> yaw;
  for (double t = 1.0; t < 18.0; t += 0.1) {
    yaw.push_back(
        {t, t + 0.1, dr.PoseAt(t + 0.1 + truth).theta_rad - dr.PoseAt(t + truth).theta_rad});
  }
  const auto r = CoarseTimeOffsetSearch(yaw, dr, {});
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_NEAR(r->time_offset_s, truth, 1e-3);
  EXPECT_GT(r->correlation, 0.99);
  // Gross PnP failures (a flipped solution, a wrong match) must not hide the answer.
  yaw[20].dyaw_rad = -3.1;
  yaw[60].dyaw_rad += 0.25;
  yaw[90].dyaw_rad -= 0.1;
  const auto robust = CoarseTimeOffsetSearch(yaw, dr, {});
  ASSERT_TRUE(robust.ok()) << robust.status().message();
  EXPECT_NEAR(robust->time_offset_s, truth, 1e-3);
  EXPECT_GE(robust->num_outliers, 1);  // the other two exceed the yaw-rate limit
}

TEST(TimeOffsetSearchTest, RefusesASessionWithoutTurns) {
  const DeadReckoningTable dr(Wiggle(false));
  std::vector<ImageYawIncrement> yaw;
  for (double t = 1.0; t < 18.0; t += 0.1) yaw.push_back({t, t + 0.1, 0.0});
  const auto r = CoarseTimeOffsetSearch(yaw, dr, {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("no turns"), std::string::npos);
  // Each cause of too few usable pairs has its own message (issue 15).
  const auto few = CoarseTimeOffsetSearch({}, dr, {});
  ASSERT_FALSE(few.ok());
  EXPECT_NE(few.status().message().find("too few consecutive images could be related"),
            std::string::npos)
      << few.status().message();
  std::vector<ImageYawIncrement> late;  // the camera an hour after the IMU
  for (int i = 0; i < 170; ++i) late.push_back({3601.0 + 0.1 * i, 3601.1 + 0.1 * i, 0.01});
  const auto off = CoarseTimeOffsetSearch(late, dr, {});
  ASSERT_FALSE(off.ok());
  EXPECT_NE(off.status().message().find("0 of 170 image pairs"), std::string::npos)
      << off.status().message();
  EXPECT_NE(off.status().message().find("170 outside the IMU data"), std::string::npos);
  EXPECT_NE(off.status().message().find("the camera stamps 3601..3618"), std::string::npos)
      << off.status().message();
  std::vector<ImageYawIncrement> fast;  // 1 rad in 0.1 s: PnP failures
  for (double t = 1.0; t < 18.0; t += 0.1) fast.push_back({t, t + 0.1, 1.0});
  const auto flipped = CoarseTimeOffsetSearch(fast, dr, {});
  ASSERT_FALSE(flipped.ok());
  EXPECT_NE(flipped.status().message().find("implausibly fast"), std::string::npos)
      << flipped.status().message();
}

TEST(KeyframeTest, SpacingAndCap) {
  const DeadReckoningTable dr(Wiggle(true));  // 5 m/s
  std::vector<double> stamps;
  for (int k = 0; k < 150; ++k) stamps.push_back(1.0 + 0.1 * k);  // 0.5 m apart
  KeyframeOptions o;
  o.min_distance_m = 0.9;  // every second frame
  o.min_rotation_rad = 10.0;
  o.max_interval_s = 10.0;
  const auto kf = SelectKeyframes(stamps, dr, 0.0, o);
  ASSERT_GT(kf.size(), 70u);
  EXPECT_EQ(kf[1] - kf[0], 2);
  o.max_keyframes = 10;
  EXPECT_EQ(SelectKeyframes(stamps, dr, 0.0, o).size(), 10u);
  // Tracks restricted to keyframes, only those seen twice.
  std::vector<TrackedFrame> frames(3);
  frames[0].points = {{1, {1, 1}, 2.0}, {2, {2, 2}, 2.0}};
  frames[1].points = {{1, {1, 2}, 2.0}};
  frames[2].points = {{1, {1, 3}, 2.0}, {2, {2, 3}, 2.0}};
  const auto tracks = TracksAtKeyframes(frames, {0, 1});
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_EQ(tracks[0].observations[1].keyframe, 1);
}

TEST(KeyframeTest, LongTracksAreCutIntoSegmentsSharingAKeyframe) {
  // One track seen in 6 keyframes; segments of at most 3: [0 1 2] [2 3 4] [4 5].
  std::vector<TrackedFrame> frames(6);
  for (int k = 0; k < 6; ++k) frames[k].points = {{7, {10.0 + k, 20.0}, 3.0}};
  const std::vector<int> kf = {0, 1, 2, 3, 4, 5};
  const auto tracks = TracksAtKeyframes(frames, kf, 3);
  ASSERT_EQ(tracks.size(), 3u);
  const std::vector<std::vector<int>> expected = {{0, 1, 2}, {2, 3, 4}, {4, 5}};
  for (size_t t = 0; t < 3; ++t) {
    ASSERT_EQ(tracks[t].observations.size(), expected[t].size());
    for (size_t i = 0; i < expected[t].size(); ++i) {
      EXPECT_EQ(tracks[t].observations[i].keyframe, expected[t][i]);
      EXPECT_DOUBLE_EQ(tracks[t].observations[i].pixel.x(), 10.0 + expected[t][i]);
    }
  }
  EXPECT_EQ(TracksAtKeyframes(frames, kf, 0).size(), 1u);  // no limit
  EXPECT_EQ(TracksAtKeyframes(frames, kf, 6).size(), 1u);  // fits
}

TEST(GroundPlaneTest, FitsThePlaneOfASyntheticDepthImage) {
  const PinholeCamera cam = SyntheticCamera();
  const Eigen::Isometry3d cfr = SyntheticCamFromRobot();
  const Eigen::Vector3d n = cfr.linear() * Eigen::Vector3d::UnitZ();
  const double d = cfr.inverse().translation().z() + 2.0;
  cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(std::nanf("")));
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      const double z = -d / n.dot(ray);  // n·(z ray) + d = 0
      if (z > 0 && z < 40) depth.at<float>(v, u) = static_cast<float>(z);
    }
  }
  const auto g = FitGroundPlane(depth, cam, {});
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->distance_m, d, 1e-3);
  EXPECT_NEAR(g->normal_cam.dot(n), 1.0, 1e-6);
  EXPECT_FALSE(FitGroundPlane(cv::Mat(), cam, {}).has_value());
}

// Each options struct names the offending field and its value; NaN never passes.
TEST(OptionsCheckTest, FeatureTrackerOptions) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(FeatureTrackerOptions().Check().ok());
  FeatureTrackerOptions o;
  o.window_px = 1;
  EXPECT_EQ(o.Check().message(), "`window_px` must be in 3..255 px (got 1)");
  o = FeatureTrackerOptions();
  o.klt_max_iterations = 0;
  EXPECT_EQ(o.Check().message(), "`klt_max_iterations` must be in 1..100 (OpenCV's range) (got 0)");
  o = FeatureTrackerOptions();
  o.klt_epsilon_px = nan;
  EXPECT_EQ(o.Check().message(), "`klt_epsilon_px` must be in (0, 100] px (got nan)");
  o = FeatureTrackerOptions();
  o.affine.radius_px = 1;
  EXPECT_EQ(o.Check().message(), "`affine.radius_px` must be in 2..30 (got 1)");
  o = FeatureTrackerOptions();
  o.ransac_confidence = 1.0;
  EXPECT_EQ(o.Check().message(), "`ransac_confidence` must be in (0, 1) (got 1)");
  for (double FeatureTrackerOptions::*field :
       {&FeatureTrackerOptions::quality_level, &FeatureTrackerOptions::min_distance_px,
        &FeatureTrackerOptions::forward_backward_px, &FeatureTrackerOptions::affine_max_shift_px,
        &FeatureTrackerOptions::ransac_threshold_px, &FeatureTrackerOptions::depth_consistency,
        &FeatureTrackerOptions::max_depth_m}) {
    FeatureTrackerOptions bad;
    bad.*field = nan;
    EXPECT_FALSE(bad.Check().ok());
    bad.*field = -1.0;
    EXPECT_FALSE(bad.Check().ok());
  }
  for (int FeatureTrackerOptions::*field :
       {&FeatureTrackerOptions::max_features, &FeatureTrackerOptions::block_size,
        &FeatureTrackerOptions::border_px, &FeatureTrackerOptions::pyramid_levels}) {
    FeatureTrackerOptions bad;
    bad.*field = -1;
    EXPECT_FALSE(bad.Check().ok());
    bad.*field = 2147483647;  // huge: refused too
    EXPECT_FALSE(bad.Check().ok());
  }
  for (double FeatureTrackerOptions::*field :
       {&FeatureTrackerOptions::min_distance_px, &FeatureTrackerOptions::forward_backward_px,
        &FeatureTrackerOptions::affine_max_shift_px, &FeatureTrackerOptions::ransac_threshold_px,
        &FeatureTrackerOptions::depth_consistency, &FeatureTrackerOptions::max_depth_m,
        &FeatureTrackerOptions::klt_epsilon_px}) {
    FeatureTrackerOptions bad;
    bad.*field = 1e300;
    EXPECT_FALSE(bad.Check().ok());
  }
  o = FeatureTrackerOptions();
  o.window_px = 100000;
  EXPECT_EQ(o.Check().message(), "`window_px` must be in 3..255 px (got 100000)");
}

TEST(OptionsCheckTest, KeyframeOptions) {
  EXPECT_TRUE(KeyframeOptions().Check().ok());
  KeyframeOptions o;
  o.min_rotation_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(o.Check().message(), "`min_rotation_rad` must be in [0, 6.28319] rad (got nan)");
  o.min_rotation_rad = 1e300;
  EXPECT_FALSE(o.Check().ok());
  o = KeyframeOptions();
  o.min_distance_m = 1e300;
  EXPECT_EQ(o.Check().message(), "`min_distance_m` must be in [0, 10000] m (got 1e+300)");
  o = KeyframeOptions();
  o.max_keyframes = 2147483647;
  EXPECT_FALSE(o.Check().ok());
  o = KeyframeOptions();
  o.max_interval_s = -0.1;
  EXPECT_FALSE(o.Check().ok());
  o = KeyframeOptions();
  o.max_keyframes = -1;
  EXPECT_FALSE(o.Check().ok());
  o = KeyframeOptions();
  o.max_track_keyframes = 1;
  EXPECT_EQ(o.Check().message(),
            "`max_track_keyframes` must be 0 (no limit) or in 2..100000 (got 1)");
  o.max_track_keyframes = 0;
  EXPECT_TRUE(o.Check().ok());
}

TEST(OptionsCheckTest, TimeOffsetSearchOptions) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(TimeOffsetSearchOptions().Check().ok());
  TimeOffsetSearchOptions o;
  o.min_offset_s = nan;
  EXPECT_EQ(o.Check().message(), "`min_offset_s` must be in [-3600, 3600] s (got nan)");
  o = TimeOffsetSearchOptions();
  o.max_offset_s = -0.5;
  EXPECT_EQ(o.Check().message(), "`max_offset_s` must be in [min_offset_s, 3600] s (got -0.5)");
  o = TimeOffsetSearchOptions();
  o.min_offset_s = -1e300;
  EXPECT_FALSE(o.Check().ok());
  o = TimeOffsetSearchOptions();
  o.step_s = 0.0;
  EXPECT_FALSE(o.Check().ok());
  o.step_s = 1e-9;  // 6e8 candidates
  EXPECT_FALSE(o.Check().ok());
  o = TimeOffsetSearchOptions();
  o.min_samples = 1;
  EXPECT_FALSE(o.Check().ok());
  for (double TimeOffsetSearchOptions::*field :
       {&TimeOffsetSearchOptions::min_yaw_rate_std_radps,
        &TimeOffsetSearchOptions::max_yaw_rate_radps, &TimeOffsetSearchOptions::outlier_mads,
        &TimeOffsetSearchOptions::min_outlier_rad}) {
    TimeOffsetSearchOptions bad;
    bad.*field = nan;
    EXPECT_FALSE(bad.Check().ok());
    bad.*field = -1.0;
    EXPECT_FALSE(bad.Check().ok());
  }
}

TEST(OptionsCheckTest, GroundPlaneOptions) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(GroundPlaneOptions().Check().ok());
  GroundPlaneOptions o;
  o.bottom_fraction = nan;
  EXPECT_EQ(o.Check().message(), "`bottom_fraction` must be in (0, 1] (got nan)");
  o = GroundPlaneOptions();
  o.stride_px = 0;
  EXPECT_FALSE(o.Check().ok());
  o = GroundPlaneOptions();
  o.iterations = 0;
  EXPECT_FALSE(o.Check().ok());
  o = GroundPlaneOptions();
  o.inlier_threshold_m = nan;
  EXPECT_FALSE(o.Check().ok());
  o = GroundPlaneOptions();
  o.min_inlier_fraction = 1.5;
  EXPECT_FALSE(o.Check().ok());
  o = GroundPlaneOptions();
  o.min_points = 2;
  EXPECT_FALSE(o.Check().ok());
}

}  // namespace
}  // namespace roughlabel::calibration
