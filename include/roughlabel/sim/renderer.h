// Renders the world from a pinhole camera: RGB (texture, Lambert shading under a sun, haze,
// a sky gradient) and the true depth (z along the optical axis), by marching each pixel's
// ray over the height map. Columns are marched bottom-up, each ray starting just short of the
// hit of the ray below it (a height field seen from above hides nothing behind a nearer hit),
// so a frame costs a few height look-ups per pixel.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "roughlabel/core/rig.h"
#include "roughlabel/core/status.h"
#include "roughlabel/sim/world.h"

namespace roughlabel::sim {

struct RenderOptions {
  double max_range_m = 400.0;    // rays longer than this see sky
  double step_relative = 0.006;  // march step as a fraction of the distance
  double min_step_m = 0.02;
  double start_fraction = 0.985;  // a ray starts at this fraction of the hit below it
  Eigen::Vector3d sun_direction = Eigen::Vector3d(0.35, 0.45, 0.82).normalized();
  double ambient = 0.38;
  double haze_distance_m = 250.0;  // exp(-distance / haze) of the ground colour survives
  double grain = 0.10;             // sub-cell texture grain (fraction of the albedo)
  int threads = 1;                 // columns are split between threads; output is identical
  // Colour from s x s samples over each pixel's area, as a camera's pixel integrates the light
  // (1: the pixel centre only, which aliases texture finer than a pixel). The sub-samples hit
  // the plane tangent to the ground at the centre ray's hit; the depth stays the centre's.
  int supersample = 1;

  // Supersampling 1..8, threads 1..256, steps > 0.
  Status Check() const;
};

struct RenderedFrame {
  cv::Mat rgb;    // CV_8UC3, RGB
  cv::Mat depth;  // CV_32FC1, metres along the optical axis; NaN where the pixel sees sky
};

class Renderer {
 public:
  Renderer(const World& world, const PinholeCamera& intrinsics, const RenderOptions& options);
  // `world_from_cam`: the optical frame (x right, y down, z forward) in the world.
  RenderedFrame Render(const Eigen::Isometry3d& world_from_cam) const;

 private:
  void RenderColumns(const Eigen::Isometry3d& world_from_cam, int u_begin, int u_end,
                     RenderedFrame* frame) const;
  const World& world_;
  PinholeCamera intrinsics_;
  RenderOptions options_;
};

}  // namespace roughlabel::sim
