#include "roughlabel/io/session_inputs.h"

namespace roughlabel::io {

void ApplyTopicOverrides(const RigTopics& overrides, RigTopics* topics) {
  auto apply = [](const std::string& value, std::string* topic) {
    if (!value.empty()) *topic = value;
  };
  apply(overrides.imu, &topics->imu);
  apply(overrides.odom, &topics->odom);
  apply(overrides.image, &topics->image);
  apply(overrides.depth, &topics->depth);
  apply(overrides.camera_info, &topics->camera_info);
  apply(overrides.right_image, &topics->right_image);
  apply(overrides.right_camera_info, &topics->right_camera_info);
}

StatusOr<ResolvedCamera> ResolveCamera(const std::optional<CameraInfoData>& info, const Rig& rig,
                                       const std::string& bag_path) {
  ResolvedCamera out;
  out.size_source =
      info ? "CameraInfo on " + rig.topics.camera_info : std::string("the rig's camera: block");
  // A CameraInfo's camera is used only when plausible: a driver's garbage must not label.
  auto plausible = [&](const char* matrix) -> StatusOr<ResolvedCamera> {
    const std::string wrong = out.camera.Implausibility();
    if (wrong.empty()) return out;
    return Status::Error("CameraInfo on " + rig.topics.camera_info + " in " + bag_path + ": its " +
                         matrix + " gives " + wrong +
                         "; fix the camera driver's calibration (or read another topic with "
                         "--topic_camera_info)");
  };
  if (info && info->P(0, 0) > 0.0 && info->P(1, 1) > 0.0 && info->P(2, 2) != 0.0) {
    out.camera = PinholeCamera::FromProjection(info->P, info->width, info->height);
    out.source = CameraSource::kCameraInfoP;
    return plausible("P");
  }
  if (info && info->K(0, 0) > 0.0 && info->K(1, 1) > 0.0) {
    out.camera = PinholeCamera{info->width,   info->height,  info->K(0, 0),
                               info->K(1, 1), info->K(0, 2), info->K(1, 2)};
    out.source = CameraSource::kCameraInfoK;
    return plausible("K");
  }
  if (!rig.camera.valid()) {
    return Status::Error("no camera model: " + bag_path + " has no CameraInfo on " +
                         rig.topics.camera_info +
                         " and the rig's camera: fx, fy are 0 (set them in the rig, or "
                         "--topic_camera_info)");
  }
  out.camera = rig.camera;
  out.source = CameraSource::kRig;
  if (info) {  // the frames are checked against this size
    out.camera.width = info->width;
    out.camera.height = info->height;
  }
  return out;
}

}  // namespace roughlabel::io
