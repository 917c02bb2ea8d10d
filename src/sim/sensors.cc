#include "roughlabel/sim/sensors.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "roughlabel/core/options_check.h"

namespace roughlabel::sim {
namespace {

// Position of a robot-frame point in the world at step k.
Eigen::Vector3d PointAt(const VehicleTrajectory& tr, size_t k, const Eigen::Vector3d& p_robot) {
  return tr.WorldFromRobotAtStep(k) * p_robot;
}

}  // namespace

std::vector<ImuSample> SimulateImu(const VehicleTrajectory& tr,
                                   const Eigen::Isometry3d& imu_from_robot, const ImuOptions& o,
                                   double duration_s, Rng& rng) {
  std::vector<ImuSample> out;
  const double dt = tr.step_s;
  const int steps_per_sample = std::max(1, static_cast<int>(std::lround(1.0 / (o.rate_hz * dt))));
  const Eigen::Isometry3d robot_from_imu = imu_from_robot.inverse();
  const Eigen::Vector3d lever = robot_from_imu.translation();
  const Eigen::Matrix3d R_robot_imu = robot_from_imu.linear();
  Eigen::Vector3d ba, bg;
  for (int i = 0; i < 3; ++i) ba[i] = rng.Normal(0.0, o.accel_bias_mps2);
  for (int i = 0; i < 3; ++i) bg[i] = rng.Normal(0.0, o.gyro_bias_radps);
  const double sample_dt = steps_per_sample * dt;
  const int half = steps_per_sample / 2;
  const Eigen::Vector3d gravity(0.0, 0.0, -o.gravity_mps2);
  for (size_t n = 0;; ++n) {
    const size_t k = n * steps_per_sample;
    const double t = k * dt;
    if (t > duration_s + 1e-9) break;
    // Mean acceleration over the sample interval [k - half, k - half + steps]:
    // (v_end - v_begin) / T from one-step position differences (exact for the integrator).
    const long k0 = static_cast<long>(k) - half;
    const long k1 = k0 + steps_per_sample;
    auto clampk = [&](long i) {
      return static_cast<size_t>(std::clamp<long>(i, 0, static_cast<long>(tr.size()) - 1));
    };
    const Eigen::Vector3d v_begin =
        (PointAt(tr, clampk(k0), lever) - PointAt(tr, clampk(k0 - 1), lever)) / dt;
    const Eigen::Vector3d v_end =
        (PointAt(tr, clampk(k1), lever) - PointAt(tr, clampk(k1 - 1), lever)) / dt;
    const Eigen::Vector3d accel_world = (v_end - v_begin) / sample_dt;
    const Eigen::Matrix3d R_world_robot = tr.WorldFromRobotAtStep(clampk(k)).linear();
    // Angular rate in the robot frame from the rotation over +-1 step.
    const Eigen::Matrix3d R_a = tr.WorldFromRobotAtStep(clampk(static_cast<long>(k) - 1)).linear();
    const Eigen::Matrix3d R_b = tr.WorldFromRobotAtStep(clampk(static_cast<long>(k) + 1)).linear();
    const Eigen::AngleAxisd delta(R_a.transpose() * R_b);
    const Eigen::Vector3d omega_robot = delta.axis() * delta.angle() / (2.0 * dt);
    const Eigen::Matrix3d R_imu_world = (R_world_robot * R_robot_imu).transpose();
    ImuSample s;
    s.t_s = t;
    s.accel_mps2 = R_imu_world * (accel_world - gravity) + ba;
    s.gyro_radps = R_robot_imu.transpose() * omega_robot + bg;
    for (int i = 0; i < 3; ++i) {
      s.accel_mps2[i] += rng.Normal(0.0, o.accel_noise_mps2);
      s.gyro_radps[i] += rng.Normal(0.0, o.gyro_noise_radps);
      ba[i] += rng.Normal(0.0, o.accel_bias_walk * std::sqrt(sample_dt));
      bg[i] += rng.Normal(0.0, o.gyro_bias_walk * std::sqrt(sample_dt));
    }
    out.push_back(s);
  }
  return out;
}

std::vector<SpeedSample> SimulateOdometry(const VehicleTrajectory& tr, const OdometryOptions& o,
                                          double duration_s, Rng& rng) {
  std::vector<SpeedSample> out;
  const double dt = tr.step_s;
  const int steps = std::max(1, static_cast<int>(std::lround(1.0 / (o.rate_hz * dt))));
  for (size_t k = 0; k < tr.size(); k += steps) {
    const double t = k * dt;
    if (t > duration_s + 1e-9) break;
    SpeedSample s;
    s.t_s = t;
    const double v = tr.speed_mps[k];
    // A standing vehicle's wheel encoders read zero: no noise at rest.
    s.speed_mps = v > 0.0 ? (1.0 + o.scale_error) * v + rng.Normal(0.0, o.speed_noise_mps) : 0.0;
    s.yaw_rate_radps =
        tr.yaw_rate_radps[k] + (v > 0.0 ? rng.Normal(0.0, o.yaw_rate_noise_radps) : 0.0);
    out.push_back(s);
  }
  return out;
}

std::vector<CameraFrameTime> ScheduleCamera(const CameraTimingOptions& o, double duration_s,
                                            Rng& rng) {
  std::vector<CameraFrameTime> out;
  for (int k = 0;; ++k) {
    CameraFrameTime f;
    f.sequence = k;
    f.capture_s = o.first_capture_s + k / o.rate_hz + rng.Normal(0.0, o.jitter_s);
    f.dropped = rng.Bernoulli(o.drop_probability);
    if (f.capture_s > duration_s) break;
    f.stamp_s = f.capture_s - o.time_offset_s;
    out.push_back(f);
  }
  return out;
}

double DepthSigma(double z_m, double fx_px, const DepthNoiseOptions& o) {
  return z_m * z_m * o.disparity_noise_px / (fx_px * o.baseline_m);
}

cv::Mat MakeStereoDepth(const cv::Mat& true_depth, double fx_px, const DepthNoiseOptions& o,
                        Rng& rng) {
  CHECK_EQ(true_depth.type(), CV_32FC1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat out(true_depth.size(), CV_32FC1, cv::Scalar(nan));
  const int rows = true_depth.rows, cols = true_depth.cols;
  for (int v = 0; v < rows; ++v) {
    const float* row = true_depth.ptr<float>(v);
    const float* up = true_depth.ptr<float>(std::max(v - 1, 0));
    const float* down = true_depth.ptr<float>(std::min(v + 1, rows - 1));
    float* dst = out.ptr<float>(v);
    for (int u = 0; u < cols; ++u) {
      const double z = row[u];
      // Draw the noise for every pixel so that the stream does not depend on validity.
      const double noise = rng.Normal();
      const bool drop = rng.Bernoulli(o.dropout_probability);
      if (!std::isfinite(z) || z < o.min_range_m || z > o.max_range_m || drop) continue;
      const float neighbours[4] = {row[std::max(u - 1, 0)], row[std::min(u + 1, cols - 1)], up[u],
                                   down[u]};
      bool edge = false;
      for (float n : neighbours) {
        if (!std::isfinite(n) || std::abs(n - z) > o.edge_jump * z) edge = true;
      }
      if (edge) continue;
      dst[u] = static_cast<float>(z + noise * DepthSigma(z, fx_px, o));
    }
  }
  return out;
}

Path TruthPath(const VehicleTrajectory& tr, const std::vector<ImuSample>& imu) {
  Path path;
  path.reserve(imu.size());
  for (const ImuSample& s : imu) {
    const size_t k = std::min(static_cast<size_t>(std::lround(s.t_s / tr.step_s)), tr.size() - 1);
    path.push_back({s.t_s, tr.x_m[k], tr.y_m[k], tr.yaw_rad[k]});
  }
  return path;
}

Status ImuOptions::Check() const {
  // Upper bounds: far beyond any real IMU (a 16 g accelerometer, a 2000 deg/s gyro).
  return AllInRange({{"rate_hz", rate_hz, 0, 1000, "Hz", true},
                     {"gravity_mps2", gravity_mps2, 0, 100, "m/s^2", true},
                     {"accel_noise_mps2", accel_noise_mps2, 0, 100, "m/s^2"},
                     {"gyro_noise_radps", gyro_noise_radps, 0, 10, "rad/s"},
                     {"accel_bias_mps2", accel_bias_mps2, 0, 100, "m/s^2"},
                     {"gyro_bias_radps", gyro_bias_radps, 0, 10, "rad/s"},
                     {"accel_bias_walk", accel_bias_walk, 0, 10, "m/s^2/sqrt(s)"},
                     {"gyro_bias_walk", gyro_bias_walk, 0, 1, "rad/s/sqrt(s)"}});
}

Status OdometryOptions::Check() const {
  ROUGHLABEL_RETURN_IF_ERROR(
      AllInRange({{"rate_hz", rate_hz, 0, 1000, "Hz", true},
                  {"speed_noise_mps", speed_noise_mps, 0, 10, "m/s"},
                  {"yaw_rate_noise_radps", yaw_rate_noise_radps, 0, 10, "rad/s"}}));
  ROUGHLABEL_CHECK_FIELD(InRange(scale_error, -0.5, 0.5), "scale_error", "in [-0.5, 0.5]",
                         scale_error);
  return Status::Ok();
}

Status CameraTimingOptions::Check() const {
  ROUGHLABEL_RETURN_IF_ERROR(AllInRange({{"rate_hz", rate_hz, 0, 1000, "Hz", true},
                                         {"first_capture_s", first_capture_s, 0, 3600, "s"}}));
  // Beyond a quarter of the frame interval the stamps stop being in order.
  ROUGHLABEL_CHECK_FIELD(InRange(jitter_s, 0.0, 0.25 / rate_hz), "jitter_s",
                         "in [0, a quarter of the frame interval] s", jitter_s);
  ROUGHLABEL_CHECK_FIELD(std::isfinite(time_offset_s) && std::abs(time_offset_s) <= 10.0,
                         "time_offset_s", "finite, at most 10 s", time_offset_s);
  ROUGHLABEL_CHECK_FIELD(drop_probability >= 0.0 && drop_probability < 1.0, "drop_probability",
                         "in [0, 1)", drop_probability);
  return Status::Ok();
}

Status DepthNoiseOptions::Check() const {
  return AllInRange({{"baseline_m", baseline_m, 0, 10, "m", true},
                     {"max_range_m", max_range_m, 0, 1000, "m", true},
                     {"disparity_noise_px", disparity_noise_px, 0, 100, "px"},
                     {"min_range_m", min_range_m, 0, max_range_m, "m"},
                     {"edge_jump", edge_jump, 0, 10, ""},
                     {"dropout_probability", dropout_probability, 0, 1, ""}});
}

}  // namespace roughlabel::sim
