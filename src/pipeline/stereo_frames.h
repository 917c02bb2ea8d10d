// Depth from a stereo pair at read (issue 18): when the rig names a right image (and its
// CameraInfo) and no depth topic, every left frame is paired with the right frame nearest in
// stamp, both are rectified (frame_rectification) into their CameraInfo's P, and SGBM
// (geometry/stereo_depth.h) gives the left frame's depth, z = fx B / d with B from the right
// P (P[3] = -fx B). Pipelines then see (left image, depth) exactly as from a depth topic.
// Internal to the pipelines.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "frame_rectification.h"
#include "roughlabel/core/rig.h"
#include "roughlabel/core/status.h"
#include "roughlabel/geometry/stereo_depth.h"
#include "roughlabel/io/bag_reader.h"
#include "roughlabel/io/session_inputs.h"

namespace roughlabel::pipeline {

struct StereoSource {
  std::string right_topic;
  Rectifier left_rectifier;   // null: the left images are rectified already
  Rectifier right_rectifier;  // null: the right images are rectified already
  double fx_px = 0.0;         // the rectified left camera's fx (px)
  double baseline_m = 0.0;    // from the right CameraInfo's P
  geometry::StereoMatcherOptions matcher;
  // "stereo /camera/right/... (B 0.21 m, SGBM 96 disparities, block 5)", for manifests.
  std::string Describe() const;
};

// The stereo source of a session: nullopt when the rig names a depth topic (the depth topic
// wins) or no right image. Errors (what, where, how to fix): the right image or CameraInfo
// topic missing in the bag, a right P without a positive baseline, left and right cameras of
// different size or intrinsics (not a rectified pair), invalid matcher options.
StatusOr<std::optional<StereoSource>> StereoSourceFor(const io::BagReader& bag, const Rig& rig,
                                                      const io::ResolvedCamera& left_camera,
                                                      const Rectifier& left_rectifier,
                                                      const geometry::StereoMatcherOptions& matcher,
                                                      const std::string& bag_path);

// Reads `image_topic`'s frames with their depth: from the stereo pair when `stereo` is set
// (a left frame without a right frame within `max_pair_dt_s` gets no depth), else from
// `depth_topic` ("" = none), all rectified with `rectifier` (the left camera's).
Status ForEachFrameWithDepth(const io::BagReader& bag, const std::string& image_topic,
                             const std::string& depth_topic,
                             const std::optional<StereoSource>& stereo, const Rectifier& rectifier,
                             io::BagReader::FrameVisitor visit, double max_pair_dt_s = 0.02,
                             StampStats* stats = nullptr);

}  // namespace roughlabel::pipeline
