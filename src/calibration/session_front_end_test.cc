// The session front end: its refusals (wording and order), frame selection, time rebasing
// and the problem it assembles, on a straight drive past a shifting texture.
#include "roughlabel/calibration/session_front_end.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>

#include "test_texture.h"

namespace roughlabel::calibration {
namespace {

constexpr double kT0 = 1000.0;  // first IMU stamp: the problem's times are relative to it

// A straight drive at `speed_mps`: IMU at 100 Hz, odometry at 50 Hz, from kT0.
SessionInputs StraightDrive(double duration_s, double speed_mps) {
  SessionInputs in;
  for (int i = 0; i <= static_cast<int>(duration_s * 100); ++i) {
    ImuSample s;
    s.t_s = kT0 + 0.01 * i;
    s.accel_mps2 = Eigen::Vector3d(0, 0, 9.81);
    in.imu.push_back(s);
  }
  for (int i = 0; i <= static_cast<int>(duration_s * 50); ++i) {
    in.speed.push_back({kT0 + 0.02 * i, speed_mps, 0.0});
  }
  in.camera.width = 320;
  in.camera.height = 240;
  in.camera.fx = in.camera.fy = 200.0;
  in.camera.cx = 160.0;
  in.camera.cy = 120.0;
  in.rig.topics = {"/imu", "/odom", "/image", "/depth", "/info", "", ""};
  in.rig.cam_from_robot.linear() = RobotFromOpticalRotation().transpose();
  in.rig.time_offset_s = 0.01;
  return in;
}

cv::Mat Texture(int w, int h, uint64_t seed) { return testing::RandomGreyTexture(w, h, seed); }

// Images at 10 Hz from kT0, the texture shifted by 1.5 px per image, depth 5 m.
void FeedImages(SessionFrontEnd* front_end, int count, bool with_depth = true) {
  const cv::Mat texture = Texture(320, 240, 7);
  const cv::Mat depth(texture.size(), CV_32FC1, cv::Scalar(5.0f));
  for (int k = 0; k < count; ++k) {
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 1.5 * (k % 20), 0, 1, 0);
    cv::Mat image;
    cv::warpAffine(texture, image, shift, texture.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
    front_end->FeedFrame(image, with_depth ? depth : cv::Mat(), kT0 + 0.1 * k, k);
  }
}

std::string CreateError(const SessionInputs& in, const FrontEndOptions& o) {
  const auto f = SessionFrontEnd::Create(in, o);
  return f.ok() ? "" : f.status().message();
}

TEST(SessionFrontEndTest, RefusesTooFewSamplesAShortSessionAndAStandingVehicle) {
  const FrontEndOptions o;
  EXPECT_EQ(CreateError(StraightDrive(20, 1.0), o), "");
  SessionInputs one_imu = StraightDrive(20, 1.0);
  one_imu.imu.resize(1);
  EXPECT_EQ(CreateError(one_imu, o),
            "topic /imu has fewer than 2 IMU messages; check topics.imu or --topic_imu");
  SessionInputs no_odom = StraightDrive(20, 1.0);
  no_odom.speed.clear();
  no_odom.imu.clear();  // the IMU is named first
  EXPECT_NE(CreateError(no_odom, o).find("/imu has fewer than 2 IMU"), std::string::npos);
  no_odom = StraightDrive(20, 1.0);
  no_odom.speed.resize(1);
  EXPECT_EQ(CheckSensorStreams(no_odom).message(),
            "topic /odom has fewer than 2 odometry messages; check topics.odom or --topic_odom");
  EXPECT_EQ(CreateError(StraightDrive(5, 1.0), o),
            "the IMU and odometry overlap for only 5 s; calibration needs at least 8 s of "
            "driving with turns and speed changes");
  EXPECT_EQ(CreateError(StraightDrive(20, 0.1), o),
            "the vehicle never moves (largest speed on /odom is 0.1 m/s): nothing can be "
            "calibrated from a standing vehicle");
  FrontEndOptions bad;
  bad.features.window_px = 1;
  EXPECT_EQ(CreateError(StraightDrive(20, 1.0), bad),
            "`features.window_px` must be in 3..255 px (got 1)");
}

TEST(SessionFrontEndTest, EndFramesRefusesTooFewImagesAndImagesWithoutDepth) {
  auto few = SessionFrontEnd::Create(StraightDrive(20, 1.0), {});
  ASSERT_TRUE(few.ok());
  FeedImages(&*few, 2);
  EXPECT_EQ(few->EndFrames().message(),
            "only 2 images on /image; check topics.image or --topic_image");
  auto no_depth = SessionFrontEnd::Create(StraightDrive(20, 1.0), {});
  ASSERT_TRUE(no_depth.ok());
  FeedImages(&*no_depth, 5, /*with_depth=*/false);
  EXPECT_EQ(no_depth->EndFrames().message(),
            "no depth image pairs with the images on /depth; check topics.depth or --topic_depth");
}

TEST(SessionFrontEndTest, FrameStepAndMaxFramesSelectTheImages) {
  FrontEndOptions o;
  o.frame_step = 2;
  o.max_frames = 3;
  auto f = SessionFrontEnd::Create(StraightDrive(20, 1.0), o);
  ASSERT_TRUE(f.ok());
  FeedImages(&*f, 10);
  ASSERT_TRUE(f->EndFrames().ok());
  ASSERT_EQ(f->frames().size(), 3u);
  EXPECT_EQ(f->frames()[1].index, 2);
  EXPECT_EQ(f->frames()[2].index, 4);
  EXPECT_NEAR(f->frames()[2].stamp_s, 0.4, 1e-9);  // relative to the first IMU stamp
  EXPECT_EQ(f->summary().frames, 3);
  EXPECT_EQ(f->summary().frames_with_depth, 3);
}

TEST(SessionFrontEndTest, BuildsTheProblemOnTimesRelativeToTheFirstImuStamp) {
  FrontEndOptions o;
  o.coarse_time_offset_search = false;
  o.initial_time_offset_s = 0.02;
  o.min_tracks = 10;
  auto f = SessionFrontEnd::Create(StraightDrive(12, 1.0), o);
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(f->t_base_s(), kT0);
  FeedImages(&*f, 50);
  ASSERT_TRUE(f->EndFrames().ok());
  const auto problem = f->BuildProblem();
  ASSERT_TRUE(problem.ok()) << problem.status().message();
  EXPECT_EQ(problem->motion.front().t_s, 0.0);
  EXPECT_EQ(problem->keyframe_stamps_s.front(), 0.0);
  // 1 m/s past keyframes every 0.5 m (KeyframeOptions) over 4.9 s of images.
  const int num_keyframes = static_cast<int>(problem->keyframe_stamps_s.size());
  EXPECT_EQ(num_keyframes, 10);
  EXPECT_EQ(f->summary().keyframes, num_keyframes);
  EXPECT_EQ(f->keyframes().size(), problem->keyframe_stamps_s.size());
  EXPECT_EQ(problem->initial_rig.time_offset_s, 0.02);
  EXPECT_EQ(problem->prior_time_offset_s, 0.01);
  EXPECT_EQ(problem->camera.fx, 200.0);
  ASSERT_FALSE(problem->tracks.empty());
  EXPECT_EQ(f->summary().tracks_used, static_cast<int>(problem->tracks.size()));
  for (const Track& t : problem->tracks) {
    ASSERT_GE(t.observations.size(), 2u);
    ASSERT_LE(t.observations.size(), 4u);  // KeyframeOptions::max_track_keyframes
    for (const TrackObservation& obs : t.observations) {
      EXPECT_LT(obs.keyframe, num_keyframes);
      EXPECT_NEAR(obs.depth_m, 5.0, 1e-6);
    }
  }
  EXPECT_TRUE(problem->ground_planes.empty());  // fit_ground_planes is off
  EXPECT_EQ(f->summary().coarse_time_offset_s, 0.0);
}

TEST(SessionFrontEndTest, TracksAreCountedBeforeTheCoarseSearchRefusesAStraightDrive) {
  FrontEndOptions o;
  o.min_tracks = 1000000;
  auto f = SessionFrontEnd::Create(StraightDrive(12, 1.0), o);
  ASSERT_TRUE(f.ok());
  FeedImages(&*f, 10);
  ASSERT_TRUE(f->EndFrames().ok());
  const auto too_few = f->BuildProblem();
  ASSERT_FALSE(too_few.ok());
  EXPECT_NE(too_few.status().message().find("feature tracks: no texture"), std::string::npos)
      << too_few.status().message();

  o.min_tracks = 10;
  auto g = SessionFrontEnd::Create(StraightDrive(12, 1.0), o);
  ASSERT_TRUE(g.ok());
  FeedImages(&*g, 40);
  ASSERT_TRUE(g->EndFrames().ok());
  EXPECT_GT(g->summary().image_yaw_samples, 20);
  const auto no_turns = g->BuildProblem();
  ASSERT_FALSE(no_turns.ok());
  EXPECT_NE(no_turns.status().message().find("time-offset search"), std::string::npos)
      << no_turns.status().message();
}

TEST(FrontEndOptionsTest, CheckNamesTheFieldPath) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(FrontEndOptions().Check().ok());
  FrontEndOptions o;
  o.keyframes.min_distance_m = nan;
  EXPECT_EQ(o.Check().message(), "`keyframes.min_distance_m` must be in [0, 10000] m (got nan)");
  o = FrontEndOptions();
  o.search.step_s = 0.0;
  EXPECT_NE(o.Check().message().find("`search.step_s` must be > 0"), std::string::npos);
  o = FrontEndOptions();
  o.ground.stride_px = 0;
  EXPECT_EQ(o.Check().message(), "`ground.stride_px` must be >= 1 (got 0)");
  o = FrontEndOptions();
  o.features.affine.min_ncc = nan;
  EXPECT_EQ(o.Check().message(), "`features.affine.min_ncc` must be in [-1, 1] (got nan)");
  o = FrontEndOptions();
  o.frame_step = 0;
  EXPECT_EQ(o.Check().message(), "`frame_step` must be >= 1 (got 0)");
  o = FrontEndOptions();
  o.max_frames = -1;
  EXPECT_FALSE(o.Check().ok());
  o = FrontEndOptions();
  o.min_duration_s = nan;
  EXPECT_EQ(o.Check().message(), "`min_duration_s` must be in [0, 86400] s (got nan)");
  o = FrontEndOptions();
  o.min_moving_speed_mps = -1;
  EXPECT_FALSE(o.Check().ok());
  o = FrontEndOptions();
  o.min_keyframes = -1;
  EXPECT_FALSE(o.Check().ok());
  o = FrontEndOptions();
  o.min_tracks = -1;
  EXPECT_FALSE(o.Check().ok());
  o = FrontEndOptions();
  o.initial_time_offset_s = std::numeric_limits<double>::infinity();
  EXPECT_NE(o.Check().message().find("`initial_time_offset_s`"), std::string::npos);
  o.initial_time_offset_s = 0.03;
  EXPECT_TRUE(o.Check().ok());
}

}  // namespace
}  // namespace roughlabel::calibration
