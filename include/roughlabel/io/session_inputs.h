// What `label` and `calibrate` both take from a session before reading its frames: the camera
// model (from the bag's CameraInfo or the rig) and the topics (the rig's, with overrides).
#pragma once

#include <optional>
#include <string>

#include "roughlabel/core/camera.h"
#include "roughlabel/core/rig.h"
#include "roughlabel/core/status.h"
#include "roughlabel/io/bag_reader.h"

namespace roughlabel::io {

// Replaces each topic of `topics` by the same field of `overrides` when that is not empty.
void ApplyTopicOverrides(const RigTopics& overrides, RigTopics* topics);

enum class CameraSource { kCameraInfoP, kCameraInfoK, kRig };

struct ResolvedCamera {
  // The model; its width x height is the size every frame must have.
  PinholeCamera camera;
  CameraSource source = CameraSource::kRig;
  // Where the image size came from, for messages: "CameraInfo on /topic" when the bag has a
  // CameraInfo (even if its matrices are unusable), else "the rig's camera: block".
  std::string size_source;

  bool from_camera_info() const { return source != CameraSource::kRig; }
};

// The camera model of a session, in this order:
//  1. CameraInfo's P (fx, fy, cx, cy, tx, ty) when P(0,0) > 0, P(1,1) > 0 and P(2,2) != 0;
//  2. else CameraInfo's K (fx, fy, cx, cy; tx = ty = 0) when K(0,0) > 0 and K(1,1) > 0
//     (a driver that fills K but leaves P zero);
//  3. else the rig's camera: block if it is valid(), at CameraInfo's size when there is a
//     CameraInfo, else at the rig's size;
//  4. else an error naming `bag_path` and `camera_info_topic`.
// A well-formed CameraInfo (P(0,0), P(1,1) > 0, P(2,2) = 1) always gives case 1, so `label`
// and `calibrate` use the same camera on every real or simulated bag. The stricter P test
// (fy and P(2,2) too) keeps a half-filled P from becoming a camera that projects nowhere.
StatusOr<ResolvedCamera> ResolveCamera(const std::optional<CameraInfoData>& info, const Rig& rig,
                                       const std::string& bag_path);

}  // namespace roughlabel::io
