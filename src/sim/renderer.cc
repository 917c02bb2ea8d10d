#include "roughlabel/sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "roughlabel/core/options_check.h"
#include "roughlabel/core/parallel.h"
#include "roughlabel/sim/random.h"

namespace roughlabel::sim {

Renderer::Renderer(const World& world, const PinholeCamera& intrinsics,
                   const RenderOptions& options)
    : world_(world), intrinsics_(intrinsics), options_(options) {
  CHECK(intrinsics_.valid());
}

RenderedFrame Renderer::Render(const Eigen::Isometry3d& world_from_cam) const {
  RenderedFrame frame;
  frame.rgb.create(intrinsics_.height, intrinsics_.width, CV_8UC3);
  frame.depth.create(intrinsics_.height, intrinsics_.width, CV_32FC1);
  // Columns are independent: the split does not change a pixel.
  ParallelFor(
      intrinsics_.width, std::max(1, options_.threads), 16, [&](int, size_t begin, size_t end) {
        RenderColumns(world_from_cam, static_cast<int>(begin), static_cast<int>(end), &frame);
      });
  return frame;
}

void Renderer::RenderColumns(const Eigen::Isometry3d& world_from_cam, int u_begin, int u_end,
                             RenderedFrame* frame) const {
  const PinholeCamera& K = intrinsics_;
  const RenderOptions& o = options_;
  const Eigen::Matrix3d R = world_from_cam.linear();
  const Eigen::Vector3d origin = world_from_cam.translation();
  const double top = world_.max_height_m() + 0.01;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Vector3d sky_zenith(0.33, 0.52, 0.85), sky_horizon(0.78, 0.84, 0.92);
  for (int u = u_begin; u < u_end; ++u) {
    double t_prev = -1.0;  // hit parameter (= camera z) of the ray below, < 0: none
    for (int v = K.height - 1; v >= 0; --v) {
      // Ray with camera-frame direction ((u - cx) / fx, (v - cy) / fy, 1): parameter t is z.
      const Eigen::Vector3d d = R * Eigen::Vector3d((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
      const double horizontal = std::sqrt(d.x() * d.x() + d.y() * d.y());
      const double length = d.norm();
      double t_hit = -1.0;
      if (!(d.z() >= 0.0 && origin.z() >= top)) {
        // Start just short of the hit below (or near the camera).
        double t = t_prev > 0.0 ? o.start_fraction * t_prev : 0.05;
        auto gap = [&](double tt) {
          const Eigen::Vector3d p = origin + tt * d;
          return p.z() - world_.Height(p.x(), p.y());
        };
        double f = gap(t);
        while (f < 0.0 && t > 0.05) {  // started below ground: back off
          t *= 0.7;
          f = gap(t);
        }
        if (f >= 0.0) {
          const double t_max = o.max_range_m / length;
          while (t < t_max) {
            const double dist = t * length;
            const double step =
                std::max(o.min_step_m, o.step_relative * dist) / std::max(horizontal, 0.2);
            const double t_next = t + step;
            const Eigen::Vector3d p = origin + t_next * d;
            if (d.z() > 0.0 && p.z() > top) break;  // climbing above every hill: sky
            const double f_next = p.z() - world_.Height(p.x(), p.y());
            if (f_next < 0.0) {
              // Bracketed: refine by the Illinois variant of false position (converges even
              // where the surface is steep), to a gap below 0.2 mm.
              double a = t, fa = f, b = t_next, fb = f_next;
              int side = 0;
              for (int it = 0; it < 20; ++it) {
                const double m = (a * fb - b * fa) / (fb - fa);
                const double fm = gap(m);
                if (std::abs(fm) < 2e-4) {
                  a = b = m;
                  fa = 0.0;
                  fb = -1.0;
                  break;
                }
                if (fm >= 0.0) {
                  a = m;
                  fa = fm;
                  if (side == 1) fb *= 0.5;
                  side = 1;
                } else {
                  b = m;
                  fb = fm;
                  if (side == -1) fa *= 0.5;
                  side = -1;
                }
              }
              t_hit = a + (b - a) * fa / (fa - fb);
              break;
            }
            t = t_next;
            f = f_next;
          }
        }
      }
      cv::Vec3b& pixel = frame->rgb.at<cv::Vec3b>(v, u);
      float& depth = frame->depth.at<float>(v, u);
      if (t_hit < 0.0) {
        const double elevation = std::clamp(d.z() / length, 0.0, 1.0);
        const Eigen::Vector3d c = sky_horizon + std::sqrt(elevation) * (sky_zenith - sky_horizon);
        for (int k = 0; k < 3; ++k) pixel[k] = static_cast<uint8_t>(c[k] * 255.0 + 0.5);
        depth = nan;
        // Keep t_prev: the next ray up starts from the last ground hit.
        continue;
      }
      t_prev = t_hit;
      const Eigen::Vector3d p = origin + t_hit * d;
      const Eigen::Vector3d n = world_.Normal(p.x(), p.y());
      // The ground's colour seen along camera-frame direction d_s hitting it at p_s.
      auto ground_colour = [&](const Eigen::Vector3d& p_s, const Eigen::Vector3d& n_s,
                               double distance) {
        const Eigen::Vector3f albedo = world_.Albedo(p_s.x(), p_s.y());
        const double lambert = std::max(0.0, n_s.dot(o.sun_direction));
        // Sub-cell grain: white noise on a 1.25 cm lattice, fixed to the ground.
        const double grain =
            1.0 + o.grain * LatticeValue(static_cast<int64_t>(std::floor(p_s.x() * 80.0)),
                                         static_cast<int64_t>(std::floor(p_s.y() * 80.0)), 4242);
        const double shade = (o.ambient + (1.0 - o.ambient) * lambert) * grain * 1.25;
        const double haze = 1.0 - std::exp(-distance / o.haze_distance_m);
        Eigen::Vector3d c;
        for (int k = 0; k < 3; ++k) c[k] = albedo[k] * shade * (1.0 - haze) + sky_horizon[k] * haze;
        return c;
      };
      Eigen::Vector3d colour = Eigen::Vector3d::Zero();
      const int s = std::max(1, o.supersample);
      if (s == 1) {
        colour = ground_colour(p, n, t_hit * length);
      } else {
        for (int i = 0; i < s; ++i) {
          for (int j = 0; j < s; ++j) {
            const double du = (i + 0.5) / s - 0.5, dv = (j + 0.5) / s - 0.5;
            const Eigen::Vector3d d_s =
                R * Eigen::Vector3d((u + du - K.cx) / K.fx, (v + dv - K.cy) / K.fy, 1.0);
            const double facing = n.dot(d_s);
            // Hit of the sub-ray on the tangent plane (the centre's hit if it grazes it).
            const double t_s = facing < -1e-9 ? n.dot(p - origin) / facing : t_hit;
            const Eigen::Vector3d p_s = origin + t_s * d_s;
            colour += ground_colour(p_s, world_.Normal(p_s.x(), p_s.y()), t_s * d_s.norm());
          }
        }
        colour /= s * s;
      }
      for (int k = 0; k < 3; ++k) {
        pixel[k] = static_cast<uint8_t>(std::clamp(colour[k], 0.0, 1.0) * 255.0 + 0.5);
      }
      depth = static_cast<float>(t_hit);
    }
  }
}

Status RenderOptions::Check() const {
  ROUGHLABEL_CHECK_FIELD(InRange(supersample, 1, 8), "supersample", "in 1..8", supersample);
  ROUGHLABEL_CHECK_FIELD(InRange(threads, 1, kMaxThreads), "threads",
                         "in 1.." + std::to_string(kMaxThreads), threads);
  return AllPositive({{"max_range_m", max_range_m},
                      {"step_relative", step_relative},
                      {"min_step_m", min_step_m},
                      {"haze_distance_m", haze_distance_m}});
}

}  // namespace roughlabel::sim
