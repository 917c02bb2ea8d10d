// Dead reckoning (thesis eq. 4.1, SPEC §4), speed interpolation, trajectory resampling and
// camera-to-path synchronisation (SPEC §5, eq. 4.2-4.3). Pure.
#pragma once

#include <string>
#include <vector>

#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"

namespace roughlabel::trajectory {

// Linear interpolation of a sampled signal (stamps ascending) at `query_t`; the first / last
// value is held outside the samples' span. Empty samples -> zeros.
std::vector<double> InterpolateLinear(const std::vector<double>& t, const std::vector<double>& y,
                                      const std::vector<double>& query_t);
// Forward speed and yaw rate of odometry interpolated to `query_t`.
std::vector<double> InterpolateSpeed(const std::vector<SpeedSample>& odom,
                                     const std::vector<double>& query_t);
std::vector<double> InterpolateYawRate(const std::vector<SpeedSample>& odom,
                                       const std::vector<double>& query_t);

// Eq. 4.1 from (0, 0, 0) at t[0]: for each step i -> i+1, dt = t[i+1] - t[i],
// theta += w_i dt / 2; x += v_i cos(theta) dt; y += v_i sin(theta) dt; theta += w_i dt / 2,
// with the speed and yaw rate of sample i (the sample that starts the step).
// A non-finite speed or yaw rate is replaced by the sample's last finite one (0 before the
// first). Errors: sizes differ, a stamp not finite, stamps not ascending (dt < 0).
StatusOr<Path> DeadReckon(const std::vector<double>& t, const std::vector<double>& speed_mps,
                          const std::vector<double>& yaw_rate_radps);

// A trajectory (e.g. from calibration, SPEC §8) resampled at `query_t`: x, y linearly,
// theta linearly after unwrapping. Query stamps outside the trajectory's span are dropped;
// `first_kept` receives the index of the first query stamp kept. Error if the trajectory
// has fewer than 2 samples or its stamps are not strictly ascending.
StatusOr<Path> ResampleTrajectory(const Path& trajectory, const std::vector<double>& query_t,
                                  int* first_kept);

enum class SyncMode { kStamp, kIndex };
StatusOr<SyncMode> ParseSyncMode(const std::string& name);  // stamp, index
std::string SyncModeName(SyncMode mode);

struct SyncOptions {
  SyncMode mode = SyncMode::kStamp;
  double time_offset_s = 0.0;  // t_imu = t_cam + time_offset_s (SPEC §1)
  // A frame whose corrected stamp is farther than this from every path sample has "no IMU
  // around its stamp" (before the first, after the last, or inside a gap).
  double max_gap_s = 0.1;
  // Nominal rates for --sync=index (eq. 4.2-4.3).
  double camera_rate_hz = 10.0;
  double imu_rate_hz = 200.0;

  // time_offset_s finite, max_gap_s >= 0, both rates > 0 (all finite).
  Status Check() const;
};

// startIndex of image k with stamp t_cam: stamp mode -> first path sample with stamp >=
// t_cam + time_offset_s; index mode -> round(k / f_cam * f_imu). -1 when there is none (the
// corrected stamp is outside the path, or the nearest sample is more than max_gap_s away;
// in index mode: beyond the end of the path).
int StartIndex(const Path& path, int frame_index, double t_cam, const SyncOptions& options);

}  // namespace roughlabel::trajectory
