#include "roughlabel/calibration/keyframes.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "roughlabel/core/options_check.h"

namespace roughlabel::calibration {

Status KeyframeOptions::Check() const {
  ROUGHLABEL_RETURN_IF_ERROR(AllInRange({{"min_distance_m", min_distance_m, 0, 10000, "m"},
                                         {"min_rotation_rad", min_rotation_rad, 0, 2 * M_PI, "rad"},
                                         {"max_interval_s", max_interval_s, 0, 86400, "s"}}));
  // 100000 keyframes is already a problem too large to solve.
  ROUGHLABEL_CHECK_FIELD(InRange(max_keyframes, 0, 100000), "max_keyframes", "in 0..100000",
                         max_keyframes);
  ROUGHLABEL_CHECK_FIELD(max_track_keyframes == 0 || InRange(max_track_keyframes, 2, 100000),
                         "max_track_keyframes", "0 (no limit) or in 2..100000",
                         max_track_keyframes);
  return Status::Ok();
}

std::vector<int> SelectKeyframes(const std::vector<double>& stamps_s, const DeadReckoningTable& dr,
                                 double time_offset_s, const KeyframeOptions& options) {
  std::vector<int> kf;
  if (stamps_s.empty() || dr.empty()) return kf;
  PathSample last;
  for (size_t i = 0; i < stamps_s.size(); ++i) {
    const PathSample p = dr.PoseAt(stamps_s[i] + time_offset_s);
    const bool take = kf.empty() ||
                      std::hypot(p.x_m - last.x_m, p.y_m - last.y_m) >= options.min_distance_m ||
                      std::abs(p.theta_rad - last.theta_rad) >= options.min_rotation_rad ||
                      stamps_s[i] - stamps_s[kf.back()] >= options.max_interval_s - 1e-9;
    if (take) {
      kf.push_back(static_cast<int>(i));
      last = p;
    }
  }
  if (options.max_keyframes > 1 && static_cast<int>(kf.size()) > options.max_keyframes) {
    std::vector<int> thinned;
    const double step = (kf.size() - 1.0) / (options.max_keyframes - 1.0);
    for (int j = 0; j < options.max_keyframes; ++j) {
      thinned.push_back(kf[static_cast<size_t>(std::lround(j * step))]);
    }
    kf = thinned;
  }
  return kf;
}

std::vector<Track> SplitTracks(std::vector<Track> tracks, int max_track_keyframes) {
  std::vector<Track> out;
  const size_t max_len = max_track_keyframes >= 2 ? max_track_keyframes : 0;
  for (Track& t : tracks) {
    const std::vector<TrackObservation>& obs = t.observations;
    if (obs.size() < 2) continue;
    if (max_len == 0 || obs.size() <= max_len) {
      out.push_back(std::move(t));
      continue;
    }
    // Segments [i, i + max_len) starting every max_len - 1 observations (one shared).
    for (size_t i = 0; i + 1 < obs.size(); i += max_len - 1) {
      Track segment;
      segment.observations.assign(obs.begin() + i, obs.begin() + std::min(obs.size(), i + max_len));
      out.push_back(std::move(segment));
    }
  }
  return out;
}

std::vector<Track> TracksAtKeyframes(const std::vector<TrackedFrame>& frames,
                                     const std::vector<int>& keyframes, int max_track_keyframes) {
  std::map<int64_t, Track> by_id;
  for (size_t k = 0; k < keyframes.size(); ++k) {
    for (const FeaturePoint& p : frames[keyframes[k]].points) {
      TrackObservation o;
      o.keyframe = static_cast<int>(k);
      o.pixel = p.pixel;
      o.depth_m = p.depth_m;
      by_id[p.track_id].observations.push_back(o);
    }
  }
  std::vector<Track> tracks;
  tracks.reserve(by_id.size());
  for (auto& [id, t] : by_id) tracks.push_back(std::move(t));
  return SplitTracks(std::move(tracks), max_track_keyframes);
}

}  // namespace roughlabel::calibration
