// Sensor models of the simulated session (SPEC §11): IMU (specific force with gravity, gyro,
// white noise, bias with a random walk), odometry (forward speed with noise and a scale
// error), camera timing (true time offset, jitter, dropped frames) and stereo depth noise.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"
#include "roughlabel/sim/random.h"
#include "roughlabel/sim/vehicle.h"

namespace roughlabel::sim {

struct ImuOptions {
  double rate_hz = 200.0;
  double accel_noise_mps2 = 0.02;  // white noise per sample (1 sigma)
  double gyro_noise_radps = 0.002;
  double accel_bias_mps2 = 0.03;  // initial bias per axis (1 sigma)
  double gyro_bias_radps = 0.001;
  double accel_bias_walk = 0.0005;  // bias random walk, per sqrt(s)
  double gyro_bias_walk = 0.00005;
  double gravity_mps2 = 9.81;

  // Rates > 0, noise levels >= 0.
  Status Check() const;
};

// IMU samples at t = n / rate_hz for t <= duration_s (t = 0: session start), in the IMU's
// axes, for an IMU at `imu_from_robot`. Specific force = R_imu_from_world (a - g) where a is
// the mean acceleration of the IMU's position over the sample interval.
std::vector<ImuSample> SimulateImu(const VehicleTrajectory& trajectory,
                                   const Eigen::Isometry3d& imu_from_robot,
                                   const ImuOptions& options, double duration_s, Rng& rng);

struct OdometryOptions {
  double rate_hz = 50.0;
  double speed_noise_mps = 0.05;
  double scale_error = 0.02;  // reported speed = (1 + scale_error) * true speed + noise
  double yaw_rate_noise_radps = 0.01;

  // Rate > 0, noise >= 0, scale error within +-50 %.
  Status Check() const;
};
std::vector<SpeedSample> SimulateOdometry(const VehicleTrajectory& trajectory,
                                          const OdometryOptions& options, double duration_s,
                                          Rng& rng);

struct CameraTimingOptions {
  double rate_hz = 10.0;
  double time_offset_s = 0.03;  // t_imu = t_cam + time_offset_s (SPEC §1)
  double jitter_s = 0.001;      // capture-interval jitter (1 sigma)
  double drop_probability = 0.01;
  double first_capture_s = 0.05;  // IMU-clock time of the first capture

  // Rate > 0, jitter >= 0, drop probability in [0, 1), offset finite.
  Status Check() const;
};

struct CameraFrameTime {
  int sequence = 0;        // capture number, counting dropped frames
  double capture_s = 0.0;  // IMU-clock time of the exposure
  double stamp_s = 0.0;    // header stamp = capture_s - time_offset_s (camera clock)
  bool dropped = false;
};
// Captures with capture_s <= duration_s.
std::vector<CameraFrameTime> ScheduleCamera(const CameraTimingOptions& options, double duration_s,
                                            Rng& rng);

struct DepthNoiseOptions {
  double disparity_noise_px = 0.15;  // stereo matching noise: sigma_z = z^2 sigma_d / (f B)
  double baseline_m = 0.21;          // MultiSense S21
  double min_range_m = 0.4;
  double max_range_m = 40.0;
  double edge_jump = 0.06;  // invalid where a neighbour differs by this fraction of z
  double dropout_probability = 0.003;

  // Noise >= 0, ranges > 0.
  Status Check() const;
};
// Depth standard deviation at range z for focal length fx (px).
double DepthSigma(double z_m, double fx_px, const DepthNoiseOptions& options);
// Stereo-like depth from the true depth (CV_32FC1, NaN = sky): noise growing with z^2,
// invalid (NaN) pixels at far range, occlusion edges and random dropouts.
cv::Mat MakeStereoDepth(const cv::Mat& true_depth, double fx_px, const DepthNoiseOptions& options,
                        Rng& rng);

// The truth trajectory (SPEC §4's planar pose of the robot frame) at the IMU stamps.
Path TruthPath(const VehicleTrajectory& trajectory, const std::vector<ImuSample>& imu);

}  // namespace roughlabel::sim
