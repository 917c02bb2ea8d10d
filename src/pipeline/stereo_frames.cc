#include "stereo_frames.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace roughlabel::pipeline {

std::string StereoSource::Describe() const {
  std::ostringstream s;
  s << "stereo " << right_topic << " (B " << baseline_m << " m, SGBM " << matcher.mode << ", "
    << geometry::NumDisparitiesFor(fx_px, baseline_m, matcher.min_range_m) << " disparities, block "
    << matcher.block_size_px << " px)";
  return s.str();
}

namespace {

bool Close(double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(1.0, std::abs(a)); }

}  // namespace

StatusOr<std::optional<StereoSource>> StereoSourceFor(const io::BagReader& bag, const Rig& rig,
                                                      const io::ResolvedCamera& left_camera,
                                                      const Rectifier& left_rectifier,
                                                      const geometry::StereoMatcherOptions& matcher,
                                                      const std::string& bag_path) {
  const RigTopics& t = rig.topics;
  if (!t.depth.empty() || t.right_image.empty()) return std::optional<StereoSource>();
  ROUGHLABEL_RETURN_IF_ERROR(matcher.Check().WithContext("stereo matcher options"));
  const std::string fix =
      " (the rig's `topics.right_image` / `topics.right_camera_info`, or "
      "--topic_right_image / --topic_right_camera_info)";
  if (Status s =
          bag.RequireTopic(t.right_image, {"sensor_msgs/Image", "sensor_msgs/CompressedImage"});
      !s.ok()) {
    return Status::Error("stereo depth: right image topic " + t.right_image + " in " + bag_path +
                         ": " + s.message() + fix);
  }
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto info, bag.ReadCameraInfo(t.right_camera_info));
  if (!info) {
    return Status::Error("stereo depth: the bag " + bag_path + " has no CameraInfo on " +
                         t.right_camera_info +
                         "; the right camera's P gives the baseline: name its topic" + fix);
  }
  const std::string where = "right CameraInfo on " + t.right_camera_info + " in " + bag_path;
  auto baseline = geometry::BaselineFromRightProjection(info->P);
  if (!baseline.ok()) return Status::Error(where + ": " + baseline.status().message());
  const PinholeCamera& left = left_camera.camera;
  PinholeCamera right{info->width,   info->height,  info->P(0, 0), info->P(1, 1),
                      info->P(0, 2), info->P(1, 2), info->P(0, 3), info->P(1, 3)};
  if (right.width != left.width || right.height != left.height || !Close(right.fx, left.fx) ||
      !Close(right.fy, left.fy) || !Close(right.cx, left.cx) || !Close(right.cy, left.cy)) {
    std::ostringstream s;
    s << where << ": the right camera (" << right.width << "x" << right.height << ", fx "
      << right.fx << ", fy " << right.fy << ", cx " << right.cx << ", cy " << right.cy
      << ") is not the left's rectified twin (" << left.width << "x" << left.height << ", fx "
      << left.fx << ", fy " << left.fy << ", cx " << left.cx << ", cy " << left.cy << " from "
      << left_camera.size_source
      << "); stereo depth needs a rectified pair whose P share fx, fy, cx, cy and the size";
    return Status::Error(s.str());
  }
  StereoSource stereo;
  stereo.right_topic = t.right_image;
  stereo.left_rectifier = left_rectifier;
  io::ResolvedCamera right_camera;
  right_camera.camera = right;
  right_camera.camera.tx = right_camera.camera.ty = 0.0;
  // `info` is set here, so the rig's lens (for the left camera without CameraInfo) is unused.
  ROUGHLABEL_ASSIGN_OR_RETURN(stereo.right_rectifier, RectifierFor(info, Rig{}, right_camera,
                                                                   t.right_camera_info, bag_path));
  stereo.fx_px = left.fx;
  stereo.baseline_m = *baseline;
  stereo.matcher = matcher;
  return std::optional<StereoSource>(std::move(stereo));
}

Status ForEachFrameWithDepth(const io::BagReader& bag, const std::string& image_topic,
                             const std::string& depth_topic,
                             const std::optional<StereoSource>& stereo, const Rectifier& rectifier,
                             io::BagReader::FrameVisitor visit, double max_pair_dt_s,
                             StampStats* stats) {
  if (!stereo) {
    return bag.ForEachFrame(image_topic, depth_topic, Rectified(rectifier, std::move(visit)),
                            max_pair_dt_s, stats);
  }
  const StereoSource& st = *stereo;
  auto rectify = [](const Rectifier& r, const cv::Mat& image) {
    return r ? r->RectifyImage(image) : image;
  };
  return bag.ForEachFrame(
      image_topic, st.right_topic,
      [&](const io::ImageFrame& left, const io::ImageFrame* right) -> Status {
        io::ImageFrame rect = left;
        rect.image = rectify(st.left_rectifier, left.image);
        if (right == nullptr) return visit(rect, nullptr);
        const cv::Mat right_rect = rectify(st.right_rectifier, right->image);
        auto depth = geometry::ComputeStereoDepth(rect.image, right_rect, st.fx_px, st.baseline_m,
                                                  st.matcher);
        if (!depth.ok()) {
          return Status::Error("frame " + std::to_string(left.index) + " of " + image_topic +
                               " with " + st.right_topic + " at stamp " +
                               std::to_string(right->stamp_s) + ": " + depth.status().message());
        }
        io::ImageFrame depth_frame;
        depth_frame.index = right->index;
        depth_frame.stamp_s = right->stamp_s;
        depth_frame.image = std::move(*depth);
        depth_frame.encoding = "32FC1";
        return visit(rect, &depth_frame);
      },
      max_pair_dt_s, stats, /*paired_is_depth=*/false);
}

}  // namespace roughlabel::pipeline
