// Rectification at read (issue 18, geometry/image_rectifier.h): the bag's CameraInfo says the
// images are distorted (a non-zero D) -> every image and depth frame a pipeline reads is
// resampled into the session's pinhole camera (io::ResolveCamera: CameraInfo's P, else K)
// before anything else sees it. Internal to the pipelines.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "roughlabel/core/rig.h"
#include "roughlabel/core/status.h"
#include "roughlabel/geometry/image_rectifier.h"
#include "roughlabel/io/bag_reader.h"
#include "roughlabel/io/session_inputs.h"

namespace roughlabel::pipeline {

using Rectifier = std::shared_ptr<const geometry::ImageRectifier>;

// The lens of the bag's CameraInfo (its K, model and D), or, when the bag has none, the rig's
// (`rig.camera` with `distortion_model` / `distortion_coeffs`, e.g. from Kalibr's camchain).
// Null when that lens has no non-zero coefficient. Errors (naming the CameraInfo topic and the
// bag, or the rig's keys): a distortion model roughlabel does not know, a coefficient count
// the model does not take, a K without focal lengths.
StatusOr<Rectifier> RectifierFor(const std::optional<io::CameraInfoData>& info, const Rig& rig,
                                 const io::ResolvedCamera& camera,
                                 const std::string& camera_info_topic, const std::string& bag_path);

// True when RectifierFor would rectify: a distorted CameraInfo, or none and a rig lens.
bool NeedsRectification(const std::optional<io::CameraInfoData>& info, const Rig& rig);

// `visit`, called with rectified copies of each frame (and its depth) when `rectifier` is set;
// `visit` itself otherwise.
io::BagReader::FrameVisitor Rectified(const Rectifier& rectifier,
                                      io::BagReader::FrameVisitor visit);

// "plumb_bob [k1, k2, p1, p2, k3]" for manifests and messages; "" without a rectifier.
std::string DescribeRectification(const Rectifier& rectifier);

}  // namespace roughlabel::pipeline
