// The calibration's front end for one session (SPEC §8): from the session's IMU, odometry,
// camera and images to the CalibrationProblem the factor graph (calibrator.h) solves. Times
// are rebased to the first IMU stamp (ROS stamps ~1.5e9 s would cost the time offset its
// precision in the Jacobians); the motion table, KLT/affine tracks, ground planes, image yaw
// increments, the coarse time-offset search, keyframes and the sensors' white noise are all
// computed here. Pure: the caller reads the bag and feeds the images one by one, so only the
// tracked features are kept, never the images.
//
//   ROUGHLABEL_ASSIGN_OR_RETURN(auto front_end, SessionFrontEnd::Create(inputs, options));
//   for (each image) front_end.FeedFrame(image, depth, stamp_s, index);
//   ROUGHLABEL_RETURN_IF_ERROR(front_end.EndFrames());
//   ROUGHLABEL_ASSIGN_OR_RETURN(CalibrationProblem problem, front_end.BuildProblem());
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <opencv2/core.hpp>
#include <vector>

#include "roughlabel/calibration/features.h"
#include "roughlabel/calibration/ground_plane.h"
#include "roughlabel/calibration/keyframes.h"
#include "roughlabel/calibration/problem.h"
#include "roughlabel/calibration/propagation.h"
#include "roughlabel/calibration/sensor_noise.h"
#include "roughlabel/calibration/time_offset_search.h"
#include "roughlabel/core/camera.h"
#include "roughlabel/core/rig.h"
#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"

namespace roughlabel::calibration {

// The session's data, stamps as recorded.
struct SessionInputs {
  std::vector<ImuSample> imu;
  std::vector<SpeedSample> speed;
  PinholeCamera camera;
  // The nominal rig: imu_from_robot, cam_from_robot, the prior time offset and sigmas; its
  // topic names only word the refusals.
  Rig rig;
};

struct FrontEndOptions {
  FeatureTrackerOptions features;
  KeyframeOptions keyframes;
  // Offsets relative to the rig's time_offset_s.
  TimeOffsetSearchOptions search;
  // false: the keyframes are selected at initial_time_offset_s (NaN: the rig's time offset)
  // and the solve starts there.
  bool coarse_time_offset_search = true;
  double initial_time_offset_s = std::numeric_limits<double>::quiet_NaN();
  bool fit_ground_planes = false;  // a plane per depth image, for the ground-plane factor
  GroundPlaneOptions ground;
  // Weight the dead reckoning (the gyro rotation factors) by the white noise measured from the
  // odometry (the gyro); false: the solver options' fixed sigmas alone.
  bool use_measured_speed_noise = true;
  bool use_measured_gyro_noise = true;
  int frame_step = 1;  // use every n-th image
  int max_frames = 0;  // 0 = all
  // Refusals: a reason instead of numbers that look fine.
  double min_duration_s = 8.0;
  double min_moving_speed_mps = 0.5;
  int min_keyframes = 10;
  int min_tracks = 50;

  Status Check() const;
};

// What the front end saw and measured, for the report.
struct FrontEndSummary {
  double duration_s = 0.0;  // IMU and odometry overlap
  int frames = 0;           // images tracked
  int frames_with_depth = 0;
  int keyframes = 0;
  int64_t tracks = 0;   // feature tracks started
  int tracks_used = 0;  // tracks (segments) seen in >= 2 keyframes
  FeatureTrackerStats tracker;
  int image_yaw_samples = 0;
  int ground_planes = 0;  // at keyframes
  double coarse_time_offset_s = 0.0;
  double coarse_correlation = 0.0;
  // The odometry's white speed noise measured from the session (0 samples: not measurable).
  WhiteNoiseEstimate speed_noise;
  bool speed_noise_used = false;  // it weighted the dead reckoning
  WhiteNoiseEstimate gyro_noise;  // the gyro's (rad/s), likewise
  bool gyro_noise_used = false;   // it weighted the gyro rotation factors
};

// Refuses fewer than 2 IMU or odometry samples (SessionFrontEnd::Create does too; a caller that
// resolves the camera in between calls it first).
Status CheckSensorStreams(const SessionInputs& inputs);

class SessionFrontEnd {
 public:
  // Refuses an invalid option, fewer than 2 IMU or odometry samples, too short an overlap of
  // the two, and a vehicle that never moves; then builds the motion table.
  static StatusOr<SessionFrontEnd> Create(SessionInputs inputs, const FrontEndOptions& options);

  // Tracks one image (stamp on the camera clock, as recorded); `depth` may be empty. Images
  // left out by frame_step and max_frames are skipped here.
  void FeedFrame(const cv::Mat& image, const cv::Mat& depth, double stamp_s, int index);
  // After the last image: refuses fewer than 3 images or none with depth, and measures the
  // image yaw increments between consecutive images.
  Status EndFrames();
  // Refuses too few tracks, runs the coarse time-offset search (its refusals too), selects the
  // keyframes (refuses too few) and assembles the problem. Stamps relative to t_base_s().
  StatusOr<CalibrationProblem> BuildProblem();

  const FrontEndSummary& summary() const { return summary_; }
  double t_base_s() const { return t_base_s_; }  // the first IMU stamp
  const DeadReckoningTable& dead_reckoning() const { return dr_; }
  const std::vector<ImageYawIncrement>& image_yaw() const { return image_yaw_; }
  // The tracked frames and, after BuildProblem, the keyframes' indices into them.
  const std::vector<TrackedFrame>& frames() const { return frames_; }
  const std::vector<int>& keyframes() const { return keyframes_; }

 private:
  SessionFrontEnd(SessionInputs inputs, const FrontEndOptions& options, double t_base_s,
                  std::vector<MotionSample> motion);
  // The initial time offset: the coarse search's, or the rig's without it.
  StatusOr<double> InitialTimeOffset();
  void MeasureNoise(CalibrationProblem* problem);

  SessionInputs in_;
  FrontEndOptions options_;
  double t_base_s_ = 0.0;
  std::vector<MotionSample> motion_;  // relative to t_base_s_
  DeadReckoningTable dr_;
  FeatureTracker tracker_;
  int frames_seen_ = 0;
  std::vector<TrackedFrame> frames_;
  std::map<int, GroundPlaneMeasurement> planes_;  // by position in frames_
  std::vector<ImageYawIncrement> image_yaw_;
  std::vector<int> keyframes_;
  FrontEndSummary summary_;
};

}  // namespace roughlabel::calibration
