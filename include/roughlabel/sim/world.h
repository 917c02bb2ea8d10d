// The simulated world: a seeded height map with a trail along the planned drive, patches of
// graded roughness (gravel, ruts, rocks) whose amplitudes span the four point-to-plane classes
// of Table 3.2, gentle hills, and an albedo texture correlated with the surface type plus fine
// random detail, so that corners can be tracked (SPEC §11). Pure data; no files.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "roughlabel/core/status.h"
#include "roughlabel/sim/drive.h"

namespace roughlabel::sim {

enum class Surface : uint8_t { kTrail = 0, kGravel = 1, kRuts = 2, kRocks = 3, kGrass = 4 };
const char* SurfaceName(Surface surface);

// A stretch of the trail, by arc length along the planned path.
struct TrailSegment {
  double begin_m = 0.0;
  double end_m = 0.0;
  Surface surface = Surface::kGravel;
};

struct WorldOptions {
  double cell_m = 0.05;     // fine grid (heights, albedo) around the path
  double margin_m = 35.0;   // fine grid within this distance of the trail
  double far_cell_m = 0.5;  // coarse grid (hills only) for the distant view
  double far_margin_m = 250.0;
  double hill_amplitude_m = 1.2;  // low-frequency relief
  double hill_wavelength_m = 140.0;
  double trail_half_width_m = 1.6;
  double trail_depression_m = 0.04;  // the worn trail lies this much below its surroundings
  // Random layout along the trail (ignored when `segments` is given): smooth trail up to
  // `first_patch_m`, then alternating gaps of trail and patches of gravel, ruts and rocks.
  double first_patch_m = 12.0;
  double patch_min_m = 10.0, patch_max_m = 25.0;
  double gap_min_m = 6.0, gap_max_m = 20.0;
  std::vector<TrailSegment> segments;  // explicit layout (tests, studies)
  // Grain amplitudes (m): near-white lattice noise with 7 cm spacing, which sets a surface's
  // point-to-plane roughness; for rocks, the height of the rocks (see docs/simulator.md).
  double trail_amplitude_m = 0.01;
  double gravel_amplitude_m = 0.08;
  double ruts_amplitude_m = 0.12;
  double rut_depth_m = 0.12;
  double rocks_amplitude_m = 0.16;
  double grass_amplitude_m = 0.03;
  // Relief (2 m .. 12 cm fractal, what the suspension feels) of the trail, the patches and
  // the grass.
  double trail_relief_m = 0.02;
  double patch_relief_m = 0.1;
  double grass_relief_m = 0.03;
  double offtrail_patches_per_ha = 25.0;  // gravel/rock blobs off the trail
  int64_t max_cells = 60000000;           // refuse worlds larger than this (memory)
  int threads = 1;                        // tiles are generated in parallel; same result

  // Cell sizes and margins > 0 and bounded (memory), amplitudes >= 0.
  Status Check() const;
};

class World {
 public:
  static constexpr int kTileCells = 128;              // cells per tile side
  static constexpr int kTileStride = kTileCells + 1;  // points per tile row (shared edges)

  // Height of the ground (m) at world (x, y): the fine grid where it exists, else hills.
  double Height(double x, double y) const {
    const double gx = (x - x0_) * inv_cell_, gy = (y - y0_) * inv_cell_;
    if (gx >= 0.0 && gy >= 0.0 && gx < max_gx_ && gy < max_gy_) {
      const int ix = static_cast<int>(gx), iy = static_cast<int>(gy);
      const int tx = ix / kTileCells, ty = iy / kTileCells;
      const Tile& tile = tiles_[static_cast<size_t>(ty) * ntx_ + tx];
      if (!tile.height.empty()) {
        const double fx = gx - ix, fy = gy - iy;
        const float* p = &tile.height[static_cast<size_t>(iy - ty * kTileCells) * kTileStride +
                                      (ix - tx * kTileCells)];
        const double a = p[0] + fx * (p[1] - p[0]);
        const double b = p[kTileStride] + fx * (p[kTileStride + 1] - p[kTileStride]);
        return a + fy * (b - a);
      }
    }
    return FarHeight(x, y);
  }
  double FarHeight(double x, double y) const;
  // Albedo (RGB in [0, 1]) at (x, y), bilinear.
  Eigen::Vector3f Albedo(double x, double y) const;
  // Unit surface normal from the height map's central differences.
  Eigen::Vector3d Normal(double x, double y) const;
  Surface SurfaceAt(double x, double y) const;  // kGrass outside the fine grid
  bool InFineGrid(double x, double y) const;
  double max_height_m() const { return max_height_; }
  double min_height_m() const { return min_height_; }

  // Fine lattice: point (ix, iy) lies at (x0 + ix * cell, y0 + iy * cell).
  double cell_m() const { return cell_; }
  double x0() const { return x0_; }
  double y0() const { return y0_; }
  int lattice_width() const { return ntx_ * kTileCells + 1; }
  int lattice_height() const { return nty_ * kTileCells + 1; }
  // NaN where the lattice point is outside every tile.
  float LatticeHeight(int ix, int iy) const;
  Surface LatticeSurface(int ix, int iy) const;
  size_t num_cells() const;  // allocated fine cells

  const std::vector<TrailSegment>& segments() const { return segments_; }
  const std::vector<PathPoint>& trail() const { return trail_; }

 private:
  struct Tile {
    std::vector<float> height;    // kTileStride^2, empty = not allocated (far field)
    std::vector<uint8_t> albedo;  // RGB
    std::vector<uint8_t> surface;
  };
  const Tile* TileAt(int ix, int iy, int* lx, int* ly) const;
  friend StatusOr<World> GenerateWorld(const WorldOptions&, const DrivePlan&, uint64_t);
  friend class WorldBuilder;

  double x0_ = 0.0, y0_ = 0.0, cell_ = 0.05, inv_cell_ = 20.0;
  double max_gx_ = 0.0, max_gy_ = 0.0;
  int ntx_ = 0, nty_ = 0;
  std::vector<Tile> tiles_;
  int fnx_ = 0, fny_ = 0;
  double fx0_ = 0.0, fy0_ = 0.0, fcell_ = 0.5;
  std::vector<float> far_height_;
  std::vector<uint8_t> far_albedo_;
  double max_height_ = 0.0, min_height_ = 0.0;
  std::vector<TrailSegment> segments_;
  std::vector<PathPoint> trail_;
};

// Builds the world around the planned drive. An error when the drive is too long for the
// fine grid (`max_cells`): the message says which flag to change.
StatusOr<World> GenerateWorld(const WorldOptions& options, const DrivePlan& plan, uint64_t seed);

}  // namespace roughlabel::sim
