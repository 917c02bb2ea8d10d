#include "roughlabel/trajectory/stream_check.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "roughlabel/core/options_check.h"

namespace roughlabel::trajectory {
namespace {

// Keeps the samples `finite` accepts and measures the kept stamps.
template <typename T, typename Finite, typename Stamp>
StreamHealth DropAndMeasure(std::vector<T>* samples, Finite finite, Stamp stamp) {
  StreamHealth h;
  h.samples_read = static_cast<int>(samples->size());
  std::vector<T> kept;
  kept.reserve(samples->size());
  for (const T& s : *samples) {
    if (!std::isfinite(stamp(s)) || !finite(s)) {
      ++h.non_finite_dropped;
      continue;
    }
    if (!kept.empty()) {
      const double gap = stamp(s) - stamp(kept.back());
      if (gap == 0.0) ++h.duplicate_stamps;
      if (gap < 0.0) ++h.backwards_stamps;
      if (gap > h.largest_gap_s) {
        h.largest_gap_s = gap;
        h.largest_gap_start_s = stamp(kept.back());
      }
    }
    kept.push_back(s);
  }
  if (!kept.empty()) {
    h.first_s = stamp(kept.front());
    h.last_s = stamp(kept.back());
  }
  *samples = std::move(kept);
  return h;
}

std::string Num(double x) {
  std::ostringstream s;
  s << std::setprecision(10) << x;
  return s.str();
}

std::string Percent(int part, int whole) {
  std::ostringstream s;
  s << std::setprecision(3) << (whole > 0 ? 100.0 * part / whole : 0.0) << " %";
  return s.str();
}

}  // namespace

StreamHealth DropNonFiniteImu(std::vector<ImuSample>* imu) {
  return DropAndMeasure(
      imu, [](const ImuSample& s) { return s.accel_mps2.allFinite() && s.gyro_radps.allFinite(); },
      [](const ImuSample& s) { return s.t_s; });
}

StreamHealth DropNonFiniteSpeed(std::vector<SpeedSample>* speed) {
  return DropAndMeasure(
      speed,
      [](const SpeedSample& s) {
        return std::isfinite(s.speed_mps) && std::isfinite(s.yaw_rate_radps);
      },
      [](const SpeedSample& s) { return s.t_s; });
}

StreamHealth DropNonFiniteStamps(std::vector<double>* stamps) {
  return DropAndMeasure(
      stamps, [](double) { return true; }, [](double t) { return t; });
}

Status CheckStreamHealth(const StreamHealth& h, const std::string& what, bool check_gaps,
                         const StreamCheckOptions& o) {
  const int n = h.samples_read;
  if (h.non_finite_dropped > o.max_non_finite_fraction * n) {
    return Status::Error(what + " has " + std::to_string(h.non_finite_dropped) + " of " +
                         std::to_string(n) + " samples with a NaN or infinite value (" +
                         Percent(h.non_finite_dropped, n) + ", more than " +
                         Num(100.0 * o.max_non_finite_fraction) +
                         " %): the sensor or its driver is broken for this session; check the "
                         "stream with `rostopic echo -b`");
  }
  if (h.backwards_stamps > 0) {
    return Status::Error(what + " has " + std::to_string(h.backwards_stamps) +
                         " stamps that go backwards; sort the messages by header stamp");
  }
  if (h.kept() >= 2 && h.duplicate_stamps > o.max_duplicate_fraction * (h.kept() - 1)) {
    return Status::Error(what + " has " + std::to_string(h.duplicate_stamps) + " of " +
                         std::to_string(h.kept()) + " stamps equal to the one before (more than " +
                         Num(100.0 * o.max_duplicate_fraction) +
                         " %): its header stamps do not advance, so there is no time to "
                         "dead-reckon over; check that the driver stamps each message");
  }
  if (check_gaps && h.largest_gap_s > o.max_gap_s) {
    return Status::Error(what + " jumps by " + Num(h.largest_gap_s) + " s after stamp " +
                         Num(h.largest_gap_start_s) + " s (more than " + Num(o.max_gap_s) +
                         " s): the path cannot be dead-reckoned across the gap; split the bag "
                         "there with `rosbag filter` (e.g. 't.to_sec() <= " +
                         Num(h.largest_gap_start_s) + "') and label each part");
  }
  return Status::Ok();
}

Status StreamCheckOptions::Check() const {
  ROUGHLABEL_CHECK_FIELD(InRange(max_non_finite_fraction, 0.0, 1.0), "max_non_finite_fraction",
                         "in [0, 1]", max_non_finite_fraction);
  ROUGHLABEL_CHECK_FIELD(Positive(max_gap_s), "max_gap_s", "> 0 s", max_gap_s);
  ROUGHLABEL_CHECK_FIELD(InRange(max_duplicate_fraction, 0.0, 1.0), "max_duplicate_fraction",
                         "in [0, 1]", max_duplicate_fraction);
  return Status::Ok();
}

}  // namespace roughlabel::trajectory
