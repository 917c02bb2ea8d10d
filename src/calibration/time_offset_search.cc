#include "roughlabel/calibration/time_offset_search.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "roughlabel/core/options_check.h"

namespace roughlabel::calibration {
namespace {

double Pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const size_t n = a.size();
  double ma = 0, mb = 0;
  for (size_t i = 0; i < n; ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < n; ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return (saa > 0 && sbb > 0) ? sab / std::sqrt(saa * sbb) : 0.0;
}

// The candidate offset whose gyro yaw increments correlate best (Pearson) with the image's,
// refined by a parabola through its neighbours' scores.
void BestOffset(const std::vector<ImageYawIncrement>& samples, const DeadReckoningTable& dr,
                const TimeOffsetSearchOptions& options, double* best_offset, double* best_score) {
  std::vector<double> image_d(samples.size()), gyro_d(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) image_d[i] = samples[i].dyaw_rad;
  std::vector<double> offsets, scores;
  for (double d = options.min_offset_s; d <= options.max_offset_s + 1e-12; d += options.step_s) {
    for (size_t i = 0; i < samples.size(); ++i) {
      gyro_d[i] =
          dr.PoseAt(samples[i].t1_s + d).theta_rad - dr.PoseAt(samples[i].t0_s + d).theta_rad;
    }
    offsets.push_back(d);
    scores.push_back(Pearson(image_d, gyro_d));
  }
  size_t best = 0;
  for (size_t i = 1; i < scores.size(); ++i)
    if (scores[i] > scores[best]) best = i;
  *best_offset = offsets[best];
  *best_score = scores[best];
  if (best > 0 && best + 1 < scores.size()) {
    const double a = scores[best - 1], b = scores[best], c = scores[best + 1];
    const double den = a - 2 * b + c;
    if (den < 0) *best_offset += 0.5 * (a - c) / den * options.step_s;
  }
}

// Why too few image pairs were usable, by the cause that removed most of them.
std::string TooFewPairsMessage(const std::vector<ImageYawIncrement>& image_yaw,
                               const DeadReckoningTable& dr, const TimeOffsetSearchOptions& o,
                               int used, int not_increasing, int too_fast, int outside) {
  std::ostringstream m;
  m << "time-offset search: only " << used << " of " << image_yaw.size()
    << " image pairs with a rotation estimate are usable (need " << o.min_samples << "; " << outside
    << " outside the IMU data, " << too_fast << " turning faster than " << o.max_yaw_rate_radps
    << " rad/s, " << not_increasing << " with stamps not increasing): ";
  const int lost = static_cast<int>(image_yaw.size()) - used;
  if (static_cast<int>(image_yaw.size()) < o.min_samples) {
    m << "too few consecutive images could be related by their tracked features; check that "
         "the images have texture and are in focus, and the image topic";
  } else if (outside > 0 && outside * 2 >= lost) {
    m << "the camera stamps " << image_yaw.front().t0_s << ".." << image_yaw.back().t1_s
      << " s do not overlap the IMU's " << dr.start_s() << ".." << dr.end_s()
      << " s (both relative to the first IMU stamp, search range " << o.min_offset_s << ".."
      << o.max_offset_s << " s); are the camera and the IMU on the same clock?";
  } else if (too_fast * 2 >= lost) {
    m << "the rotations measured from the images are implausibly fast; check the camera "
         "intrinsics (CameraInfo or the rig's camera) and the depth topic";
  } else {
    m << "the image stamps do not increase; check the image topic's header stamps";
  }
  return m.str();
}

}  // namespace

Status TimeOffsetSearchOptions::Check() const {
  // An hour either side: a camera clock further off is a different session.
  ROUGHLABEL_CHECK_FIELD(InRange(min_offset_s, -3600.0, 3600.0), "min_offset_s",
                         "in [-3600, 3600] s", min_offset_s);
  ROUGHLABEL_CHECK_FIELD(InRange(max_offset_s, min_offset_s, 3600.0), "max_offset_s",
                         "in [min_offset_s, 3600] s", max_offset_s);
  // Also bounds the number of candidates (a tiny step would search for hours).
  ROUGHLABEL_CHECK_FIELD(Positive(step_s) && (max_offset_s - min_offset_s) / step_s <= 1e6,
                         "step_s", "> 0 and at least (max_offset_s - min_offset_s) / 1e6", step_s);
  ROUGHLABEL_CHECK_FIELD(min_samples >= 2, "min_samples", ">= 2", min_samples);
  ROUGHLABEL_CHECK_FIELD(NonNegative(min_yaw_rate_std_radps), "min_yaw_rate_std_radps", ">= 0",
                         min_yaw_rate_std_radps);
  ROUGHLABEL_CHECK_FIELD(Positive(max_yaw_rate_radps), "max_yaw_rate_radps", "> 0",
                         max_yaw_rate_radps);
  ROUGHLABEL_CHECK_FIELD(Positive(outlier_mads), "outlier_mads", "> 0", outlier_mads);
  ROUGHLABEL_CHECK_FIELD(NonNegative(min_outlier_rad), "min_outlier_rad", ">= 0", min_outlier_rad);
  return Status::Ok();
}

StatusOr<TimeOffsetSearchResult> CoarseTimeOffsetSearch(
    const std::vector<ImageYawIncrement>& image_yaw, const DeadReckoningTable& dr,
    const TimeOffsetSearchOptions& options) {
  if (dr.empty()) return Status::Error("time-offset search: no IMU samples");
  // Only intervals inside the IMU data for every candidate offset.
  std::vector<ImageYawIncrement> used;
  std::vector<double> rate;
  int not_increasing = 0, too_fast = 0, outside = 0;
  for (const ImageYawIncrement& s : image_yaw) {
    if (!(s.t1_s > s.t0_s)) {
      ++not_increasing;
      continue;
    }
    if (!std::isfinite(s.dyaw_rad) ||
        std::abs(s.dyaw_rad) > options.max_yaw_rate_radps * (s.t1_s - s.t0_s)) {
      ++too_fast;
      continue;
    }
    if (s.t0_s + options.min_offset_s < dr.start_s() ||
        s.t1_s + options.max_offset_s > dr.end_s()) {
      ++outside;
      continue;
    }
    used.push_back(s);
    rate.push_back(s.dyaw_rad / (s.t1_s - s.t0_s));
  }
  TimeOffsetSearchResult r;
  r.num_samples = static_cast<int>(used.size());
  if (r.num_samples < options.min_samples) {
    return Status::Error(TooFewPairsMessage(image_yaw, dr, options, r.num_samples, not_increasing,
                                            too_fast, outside));
  }
  double mean = 0, var = 0;
  for (double x : rate) mean += x;
  mean /= rate.size();
  for (double x : rate) var += (x - mean) * (x - mean);
  r.yaw_rate_std_radps = std::sqrt(var / rate.size());
  if (r.yaw_rate_std_radps < options.min_yaw_rate_std_radps) {
    std::ostringstream m;
    m << "time-offset search: the yaw rate seen in the images hardly changes (std "
      << r.yaw_rate_std_radps << " rad/s < " << options.min_yaw_rate_std_radps
      << "): the session has no turns, so the time offset and the camera rotation cannot be "
         "calibrated; record a drive with turns";
    return Status::Error(m.str());
  }
  BestOffset(used, dr, options, &r.time_offset_s, &r.correlation);
  // Drop increments that disagree with the gyro at the first answer, then search again.
  std::vector<double> abs_res(used.size());
  for (size_t i = 0; i < used.size(); ++i) {
    const double g = dr.PoseAt(used[i].t1_s + r.time_offset_s).theta_rad -
                     dr.PoseAt(used[i].t0_s + r.time_offset_s).theta_rad;
    abs_res[i] = std::abs(used[i].dyaw_rad - g);
  }
  std::vector<double> sorted = abs_res;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double mad = sorted[sorted.size() / 2];
  const double limit = std::max(options.min_outlier_rad, options.outlier_mads * mad);
  std::vector<ImageYawIncrement> kept;
  for (size_t i = 0; i < used.size(); ++i) {
    if (abs_res[i] <= limit) kept.push_back(used[i]);
  }
  r.num_outliers = static_cast<int>(used.size() - kept.size());
  if (static_cast<int>(kept.size()) >= options.min_samples && r.num_outliers > 0) {
    BestOffset(kept, dr, options, &r.time_offset_s, &r.correlation);
  }
  return r;
}

}  // namespace roughlabel::calibration
