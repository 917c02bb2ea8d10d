#include "roughlabel/pointcloud/depth_fusion.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <string>

#include "roughlabel/core/options_check.h"

namespace roughlabel::pointcloud {
namespace {

bool ValidDepth(float z) { return std::isfinite(z) && z > 0.0f; }

Status CheckImage(const cv::Mat& m, int type, const PinholeCamera& camera,
                  const std::string& what) {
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
  float z;      // in the target camera
  float var_s;  // sigma^2 at the range the view saw it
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

  FusedDepth out;
  std::vector<double> xn(W), yn(H);
  for (int u = 0; u < W; ++u) xn[u] = (u - cx) / fx;
  for (int v = 0; v < H; ++v) yn[v] = (v - cy) / fy;
  const float max_range = static_cast<float>(o.max_range_m);
  // Appends the view's samples that land on a region pixel, moved by T; every step-th row
  // and column of the view.
  auto project = [&](const DepthView& view, const Eigen::Isometry3d& T, int step,
                     std::vector<Sample>* out_samples) {
    const Eigen::Matrix3d R = T.linear();
    const Eigen::Vector3d t = T.translation();
    for (int v = 0; v < H; v += step) {
      const float* d = view.depth_m.ptr<float>(v);
      // Row terms: R * (x z, y z, z) = z (R.col(0) x + R.col(1) y + R.col(2)).
      const Eigen::Vector3d row = R.col(1) * yn[v] + R.col(2);
      for (int u = 0; u < W; u += step) {
        const float zs = d[u];
        if (!ValidDepth(zs) || zs > max_range) continue;
        const Eigen::Vector3d p = (R.col(0) * xn[u] + row) * static_cast<double>(zs) + t;
        if (!(p.z() > 0.0)) continue;
        const double inv_z = 1.0 / p.z();
        const double pu = fx * p.x() * inv_z + cx + 0.5, pv = fy * p.y() * inv_z + cy + 0.5;
        if (!(pu >= 0.0 && pu < W && pv >= 0.0 && pv < H)) continue;
        // Nearest pixel (round half up; pu, pv >= 0 here).
        const int tu = static_cast<int>(pu), tv = static_cast<int>(pv);
        if (!region.ptr<uint8_t>(tv)[tu]) continue;
        const double sg = DepthSigma(zs, o);
        out_samples->push_back(
            {tv * W + tu, static_cast<float>(p.z()), static_cast<float>(sg * sg)});
      }
    }
  };

  // The target's own depth on the region.
  cv::Mat ref(H, W, CV_32FC1, cv::Scalar(nan));
  for (int v = 0; v < H; ++v) {
    const float* d = target_depth.ptr<float>(v);
    const uint8_t* m = region.ptr<uint8_t>(v);
    float* r = ref.ptr<float>(v);
    for (int u = 0; u < W; ++u) {
      if (m[u] && ValidDepth(d[u])) r[u] = d[u];
    }
  }
  thread_local std::vector<uint8_t> own;
  own.assign(static_cast<size_t>(W) * H, 0);
  float* refp = ref.ptr<float>(0);
  for (int i = 0; i < W * H; ++i) own[i] = std::isfinite(refp[i]) ? 1 : 0;

  // Alignment (see the header): point-to-plane against the target's own depth with the ground
  // normal n, r = n . (p - q), and a correction of 3 degrees of freedom, the rotations about
  // two axes e1, e2 perpendicular to n and a shift along n (what a planar pose misses of the
  // vehicle's pitch, roll and height): r' = r + a e1 . (p x n) + b e2 . (p x n) + c. Weighted
  // least squares on every align_step-th row and column of the view, twice (the second over
  // the first fit's 3 sigma); then the view is moved by the correction and projected again.
  std::vector<Eigen::Isometry3d> poses;
  for (const DepthView& view : views) poses.push_back(view.target_from_view);
  const double up_norm = o.ground_normal.norm();
  if (o.align && up_norm > 0.0) {
    const Eigen::Vector3d n = o.ground_normal / up_norm;
    const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
    std::vector<Sample> fit_samples;
    for (size_t i = 0; i < views.size(); ++i) {
      fit_samples.clear();
      project(views[i], poses[i], o.align_step, &fit_samples);
      Eigen::Vector3d fit = Eigen::Vector3d::Zero();
      bool fitted = false;
      for (int pass = 0; pass < 2; ++pass) {
        Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
        Eigen::Vector3d b = Eigen::Vector3d::Zero();
        int count = 0;
        for (const Sample& smp : fit_samples) {
          if (!own[smp.pixel]) continue;
          const double zt = refp[smp.pixel];
          const double st = DepthSigma(zt, o);
          const double var = st * st + smp.var_s;
          const int u = smp.pixel % W, v = smp.pixel / W;
          const Eigen::Vector3d ray(xn[u], yn[v], 1.0);
          const Eigen::Vector3d p = ray * smp.z;
          const double r = n.dot(ray) * (smp.z - zt);
          const Eigen::Vector3d pn = p.cross(n);
          const Eigen::Vector3d J(e1.dot(pn), e2.dot(pn), 1.0);
          const double gate =
              pass == 0 ? o.gate_sigmas * std::sqrt(var) + o.min_gate_m : 3.0 * std::sqrt(var);
          if (!(std::abs(r + J.dot(fit)) <= gate)) continue;
          const double w = 1.0 / var;
          A += w * J * J.transpose();
          b -= w * r * J;
          ++count;
        }
        if (count < o.min_align_samples) break;
        const Eigen::Vector3d next = A.ldlt().solve(b);
        if (!next.allFinite()) break;
        fit = next;
        fitted = true;
      }
      if (!fitted) continue;
      Eigen::Isometry3d correction = Eigen::Isometry3d::Identity();
      const Eigen::Vector3d omega = fit[0] * e1 + fit[1] * e2;
      if (omega.norm() > 0.0) {
        correction.linear() =
            Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
      }
      correction.translation() = fit[2] * n;
      poses[i] = correction * poses[i];
      ++out.views_aligned;
    }
  }

  // Neighbour samples that land on a region pixel.
  thread_local std::vector<Sample> samples;
  samples.clear();
  for (size_t i = 0; i < views.size(); ++i) project(views[i], poses[i], 1, &samples);
  // The reference where the target has no depth: the nearest sample.
  for (const Sample& s : samples) {
    if (!own[s.pixel] && !(refp[s.pixel] <= s.z)) refp[s.pixel] = s.z;
  }

  // Inverse-variance weighted mean of the gated samples.
  // Reused by the calling thread (a fresh 2 x 4.5 MB per frame was mostly page faults).
  thread_local std::vector<double> sum_w, sum_wz;
  sum_w.assign(static_cast<size_t>(W) * H, 0.0);
  sum_wz.assign(sum_w.size(), 0.0);
  for (int i = 0; i < W * H; ++i) {
    if (!own[i]) continue;
    const double z = refp[i];
    const double s = DepthSigma(z, o);
    sum_w[i] = 1.0 / (s * s);
    sum_wz[i] = sum_w[i] * z;
  }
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
