// Sensor-stream hygiene before anything is computed from a session (issue 15): samples with a
// non-finite value are dropped and counted, and a stream is refused with the reason when too
// many are bad, when its stamps jump (a gap too long to dead-reckon across) or when they do not
// advance (all identical). Pure: the pipelines read the bag and call it.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"

namespace roughlabel::trajectory {

struct StreamCheckOptions {
  // More than this fraction of a stream's samples non-finite: refused (1 %).
  double max_non_finite_fraction = 0.01;
  // A gap between consecutive IMU or odometry stamps longer than this is not dead-reckoned
  // across: the session is refused (split the bag at the gap).
  double max_gap_s = 1.0;
  // More than this fraction of samples stamped like the one before: refused (stamps that do
  // not advance carry no time for dead reckoning).
  double max_duplicate_fraction = 0.1;

  // Fractions in [0, 1], max_gap_s > 0, all finite.
  Status Check() const;
};

// What one stream looked like, after dropping (the counts go to the manifest / report).
struct StreamHealth {
  int samples_read = 0;
  int non_finite_dropped = 0;  // a stamp, acceleration, gyro, speed or yaw rate NaN or inf
  int duplicate_stamps = 0;    // stamp equal to the previous kept sample's
  int backwards_stamps = 0;    // stamp below the previous kept sample's
  double first_s = std::numeric_limits<double>::quiet_NaN();
  double last_s = std::numeric_limits<double>::quiet_NaN();
  double largest_gap_s = 0.0;
  double largest_gap_start_s = 0.0;  // stamp of the sample before the largest gap
  int kept() const { return samples_read - non_finite_dropped; }
};

// Drop every sample with a non-finite stamp, acceleration or gyro component (in place, order
// kept) and measure the rest.
StreamHealth DropNonFiniteImu(std::vector<ImuSample>* imu);
// Likewise for a non-finite stamp, speed or yaw rate.
StreamHealth DropNonFiniteSpeed(std::vector<SpeedSample>* speed);
// Likewise for camera stamps.
StreamHealth DropNonFiniteStamps(std::vector<double>* stamps);

// Refuses a stream (`what`, e.g. "IMU topic /imu/data in s.bag") with too many non-finite
// samples or duplicate stamps, backwards stamps, or (check_gaps) a gap longer than max_gap_s.
Status CheckStreamHealth(const StreamHealth& health, const std::string& what, bool check_gaps,
                         const StreamCheckOptions& options);

}  // namespace roughlabel::trajectory
