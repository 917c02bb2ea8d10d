#include "roughlabel/pointcloud/depth_fusion.h"

#include <cmath>
#include <limits>
#include <string>

#include "roughlabel/core/options_check.h"

namespace roughlabel::pointcloud {
namespace {

bool ValidDepth(float z) { return std::isfinite(z) && z > 0.0f; }

Status CheckImage(const cv::Mat& m, int type, const PinholeCamera& camera, const std::string& what) {
  if (m.empty() || m.type() != type || m.cols != camera.width || m.rows != camera.height) {
    return Status::Error(what + " must be " + (type == CV_32FC1 ? "CV_32FC1" : "CV_8UC1") + " " +
                         std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                         " (the camera's size), got " + std::to_string(m.cols) + "x" +
                         std::to_string(m.rows) + " type " + std::to_string(m.type()) +
                         "; pass depth registered to the colour camera");
  }
  return Status::Ok();
}

struct Sample {
  int32_t pixel;
  float z;       // in the target camera
  float var_s;   // sigma^2 at the range the view saw it
};

}  // namespace

Status DepthFusionOptions::Check() const {
  return AllInRange({{"sigma_at_1m_m", sigma_at_1m_m, 0.0, 1.0, "m", true},
                     {"max_range_m", max_range_m, 0.0, 1000.0, "m", true},
                     {"gate_sigmas", gate_sigmas, 0.0, 100.0, "", true},
                     {"min_gate_m", min_gate_m, 0.0, 10.0, "m"}});
}

StatusOr<FusedDepth> FuseDepth(const cv::Mat& target_depth, const PinholeCamera& camera,
                               const cv::Mat& region, const std::vector<DepthView>& views,
                               const DepthFusionOptions& o) {
  ROUGHLABEL_RETURN_IF_ERROR(o.Check());
  if (!camera.valid()) {
    return Status::Error("depth fusion needs a camera with a size and focal lengths > 0");
  }
  ROUGHLABEL_RETURN_IF_ERROR(CheckImage(target_depth, CV_32FC1, camera, "the target depth"));
  ROUGHLABEL_RETURN_IF_ERROR(CheckImage(region, CV_8UC1, camera, "the fusion region"));
  for (size_t i = 0; i < views.size(); ++i) {
    ROUGHLABEL_RETURN_IF_ERROR(
        CheckImage(views[i].depth_m, CV_32FC1, camera, "neighbour depth " + std::to_string(i)));
    if (!views[i].target_from_view.matrix().allFinite()) {
      return Status::Error("neighbour depth " + std::to_string(i) +
                           " has a non-finite pose; check the trajectory");
    }
  }
  const int W = camera.width, H = camera.height;
  const double fx = camera.fx, fy = camera.fy, cx = camera.cx, cy = camera.cy;
  const float nan = std::numeric_limits<float>::quiet_NaN();

  // Neighbour samples that land on a region pixel.
  std::vector<Sample> samples;
  std::vector<double> xn(W), yn(H);
  for (int u = 0; u < W; ++u) xn[u] = (u - cx) / fx;
  for (int v = 0; v < H; ++v) yn[v] = (v - cy) / fy;
  const float max_range = static_cast<float>(o.max_range_m);
  for (const DepthView& view : views) {
    const Eigen::Matrix3d R = view.target_from_view.linear();
    const Eigen::Vector3d t = view.target_from_view.translation();
    for (int v = 0; v < H; ++v) {
      const float* d = view.depth_m.ptr<float>(v);
      // Row terms: R * (x z, y z, z) = z (R.col(0) x + R.col(1) y + R.col(2)).
      const Eigen::Vector3d row = R.col(1) * yn[v] + R.col(2);
      for (int u = 0; u < W; ++u) {
        const float zs = d[u];
        if (!ValidDepth(zs) || zs > max_range) continue;
        const Eigen::Vector3d p = (R.col(0) * xn[u] + row) * static_cast<double>(zs) + t;
        if (!(p.z() > 0.0)) continue;
        const double pu = fx * p.x() / p.z() + cx, pv = fy * p.y() / p.z() + cy;
        if (!(pu > -0.5 && pu < W - 0.5 && pv > -0.5 && pv < H - 0.5)) continue;
        const int tu = static_cast<int>(std::lround(pu)), tv = static_cast<int>(std::lround(pv));
        if (tu < 0 || tu >= W || tv < 0 || tv >= H || !region.ptr<uint8_t>(tv)[tu]) continue;
        const double s = DepthSigma(zs, o);
        samples.push_back({tv * W + tu, static_cast<float>(p.z()), static_cast<float>(s * s)});
      }
    }
  }

  // The reference depth: the target's own, else the nearest sample.
  cv::Mat ref(H, W, CV_32FC1, cv::Scalar(nan));
  for (int v = 0; v < H; ++v) {
    const float* d = target_depth.ptr<float>(v);
    const uint8_t* m = region.ptr<uint8_t>(v);
    float* r = ref.ptr<float>(v);
    for (int u = 0; u < W; ++u) {
      if (m[u] && ValidDepth(d[u])) r[u] = d[u];
    }
  }
  std::vector<uint8_t> own(static_cast<size_t>(W) * H, 0);
  float* refp = ref.ptr<float>(0);
  for (int i = 0; i < W * H; ++i) own[i] = std::isfinite(refp[i]) ? 1 : 0;
  for (const Sample& s : samples) {
    if (!own[s.pixel] && !(refp[s.pixel] <= s.z)) refp[s.pixel] = s.z;
  }

  // Inverse-variance weighted mean of the gated samples.
  std::vector<double> sum_w(static_cast<size_t>(W) * H, 0.0), sum_wz(sum_w.size(), 0.0);
  for (int i = 0; i < W * H; ++i) {
    if (!own[i]) continue;
    const double z = refp[i];
    const double s = DepthSigma(z, o);
    sum_w[i] = 1.0 / (s * s);
    sum_wz[i] = sum_w[i] * z;
  }
  FusedDepth out;
  for (const Sample& s : samples) {
    const double z_ref = refp[s.pixel];
    const double s_ref = DepthSigma(z_ref, o);
    const double gate = o.gate_sigmas * std::sqrt(s_ref * s_ref + s.var_s) + o.min_gate_m;
    if (!(std::abs(s.z - z_ref) <= gate)) continue;
    const double w = 1.0 / s.var_s;
    sum_w[s.pixel] += w;
    sum_wz[s.pixel] += w * s.z;
    ++out.samples;
  }
  out.depth_m = cv::Mat(H, W, CV_32FC1, cv::Scalar(nan));
  float* fused = out.depth_m.ptr<float>(0);
  for (int i = 0; i < W * H; ++i) {
    if (!(sum_w[i] > 0.0)) continue;
    fused[i] = static_cast<float>(sum_wz[i] / sum_w[i]);
    if (!own[i]) ++out.pixels_filled;
  }
  return out;
}

}  // namespace roughlabel::pointcloud
