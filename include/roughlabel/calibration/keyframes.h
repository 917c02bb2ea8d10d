// Keyframe selection (SPEC §8): a new keyframe once the robot has moved or turned enough since
// the last one (or after a maximum interval), capped so that a long session stays a problem
// Ceres solves quickly; and the feature tracks restricted to the keyframes.
#pragma once

#include <vector>

#include "roughlabel/calibration/features.h"
#include "roughlabel/calibration/problem.h"
#include "roughlabel/calibration/propagation.h"
#include "roughlabel/core/status.h"

namespace roughlabel::calibration {

struct KeyframeOptions {
  double min_distance_m = 0.5;
  double min_rotation_rad = 0.05;
  double max_interval_s = 0.5;
  int max_keyframes = 300;  // 0 or 1: no cap
  // A landmark lives for at most this many keyframes; a longer track is cut into segments that
  // overlap by one keyframe, each its own landmark (0 = no limit). KLT drifts: on simulated
  // 60 s sessions the error of a track against the truth grows from 0.35 px at its second
  // keyframe to 1.7 px after twelve, and long drifting tracks pulled the camera's forward
  // position 5-11 cm off (docs/calibration.md).
  int max_track_keyframes = 4;

  Status Check() const;
};

// Indices into `stamps_s` (camera clock) of the keyframes; motion measured by dead reckoning
// at stamp + time_offset_s.
std::vector<int> SelectKeyframes(const std::vector<double>& stamps_s, const DeadReckoningTable& dr,
                                 double time_offset_s, const KeyframeOptions& options);

// Tracks with at least two observations; a track longer than max_track_keyframes (>= 2; else
// no limit) is cut into segments of that many observations that share one with the next.
std::vector<Track> SplitTracks(std::vector<Track> tracks, int max_track_keyframes);

// Tracks seen in at least two keyframes, in track-id order, with keyframe indices 0..K-1 into
// `keyframes`.
std::vector<Track> TracksAtKeyframes(const std::vector<TrackedFrame>& frames,
                                     const std::vector<int>& keyframes,
                                     int max_track_keyframes = 0);

}  // namespace roughlabel::calibration
