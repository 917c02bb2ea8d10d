#include "frame_rectification.h"

#include <cstdio>
#include <utility>

namespace roughlabel::pipeline {

namespace {

// The rig's lens as a CameraInfo would carry it (K from the rig's camera).
io::CameraInfoData RigLens(const Rig& rig) {
  io::CameraInfoData lens;
  lens.width = rig.camera.width;
  lens.height = rig.camera.height;
  lens.K << rig.camera.fx, 0.0, rig.camera.cx, 0.0, rig.camera.fy, rig.camera.cy, 0.0, 0.0, 1.0;
  lens.distortion_model = rig.distortion_model;
  lens.D = rig.distortion_coeffs;
  return lens;
}

}  // namespace

bool NeedsRectification(const std::optional<io::CameraInfoData>& info, const Rig& rig) {
  return info ? info->distorted() : RigLens(rig).distorted();
}

StatusOr<Rectifier> RectifierFor(const std::optional<io::CameraInfoData>& bag_info, const Rig& rig,
                                 const io::ResolvedCamera& camera,
                                 const std::string& camera_info_topic,
                                 const std::string& bag_path) {
  const std::optional<io::CameraInfoData> info = bag_info ? bag_info : RigLens(rig);
  if (!info->distorted()) return Rectifier();
  const std::string where = bag_info
                                ? "CameraInfo on " + camera_info_topic + " in " + bag_path
                                : "the rig's camera distortion_model / distortion_coeffs (" +
                                      bag_path + " has no CameraInfo on " + camera_info_topic + ")";
  auto model = geometry::ParseDistortionModel(info->distortion_model);
  if (!model.ok()) {
    return Status::Error(where + ": " + model.status().message() +
                         "; rectify the images before labeling (image_proc)");
  }
  if (!bag_info && !(info->K(0, 0) > 0.0 && info->K(1, 1) > 0.0)) {
    return Status::Error(where +
                         ": the rig's camera has no fx, fy; give its intrinsics (Kalibr's "
                         "cam0.intrinsics or camera.fx, fy, cx, cy)");
  }
  geometry::LensDistortion lens;
  lens.model = *model;
  lens.coeffs = info->D;
  // Drivers pad D with zeros (plumb_bob published with 8 or 14 entries): drop trailing zeros
  // beyond what the model takes.
  const size_t keep = geometry::MaxDistortionCoeffs(lens.model);
  while (lens.coeffs.size() > keep && lens.coeffs.back() == 0.0) lens.coeffs.pop_back();
  if (lens.model == geometry::DistortionModel::kRationalPolynomial) lens.coeffs.resize(keep, 0.0);
  auto rectifier =
      geometry::ImageRectifier::Create(info->K, lens, info->width, info->height, camera.camera);
  if (!rectifier.ok()) return rectifier.status().WithContext(where);
  return std::make_shared<const geometry::ImageRectifier>(std::move(*rectifier));
}

io::BagReader::FrameVisitor Rectified(const Rectifier& rectifier,
                                      io::BagReader::FrameVisitor visit) {
  if (!rectifier) return visit;
  return [rectifier, visit = std::move(visit)](const io::ImageFrame& image,
                                               const io::ImageFrame* depth) -> Status {
    io::ImageFrame rect = image;
    rect.image = rectifier->RectifyImage(image.image);
    if (depth == nullptr) return visit(rect, nullptr);
    io::ImageFrame rect_depth = *depth;
    rect_depth.image = rectifier->RectifyDepth(depth->image);
    return visit(rect, &rect_depth);
  };
}

std::string DescribeRectification(const Rectifier& rectifier) {
  if (!rectifier) return "";
  std::string out = geometry::DistortionModelName(rectifier->lens().model) + " [";
  char buffer[32];
  for (size_t i = 0; i < rectifier->lens().coeffs.size(); ++i) {
    std::snprintf(buffer, sizeof(buffer), "%s%.17g", i ? ", " : "", rectifier->lens().coeffs[i]);
    out += buffer;
  }
  return out + "]";
}

}  // namespace roughlabel::pipeline
