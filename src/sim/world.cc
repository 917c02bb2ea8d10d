#include "roughlabel/sim/world.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "roughlabel/core/options_check.h"
#include "roughlabel/core/parallel.h"

namespace roughlabel::sim {
namespace {

double Smoothstep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

using Rgb = Eigen::Vector3d;
const Rgb kGrass(0.27, 0.38, 0.15);
const Rgb kDryGrass(0.52, 0.49, 0.30);
const Rgb kDirt(0.60, 0.49, 0.36);
const Rgb kGravel(0.57, 0.56, 0.53);
const Rgb kMud(0.40, 0.32, 0.24);
const Rgb kRock(0.47, 0.46, 0.44);

uint8_t ToByte(double v) { return static_cast<uint8_t>(std::clamp(v, 0.0, 1.0) * 255.0 + 0.5); }

// A segment of the trail's centreline, for exact point-to-segment distances.
struct CentreSegment {
  Eigen::Vector2d a, b;
  double s_a = 0.0, length = 0.0;
};

struct Blob {
  Eigen::Vector2d centre;
  double radius_m = 0.0;
  Surface surface = Surface::kGravel;
};

// A bed of discrete rocks: on a 0.35 m lattice, each cell holds (with probability 0.7) a
// domed rock of radius 8-16 cm and height 0.5-1 x `height_m` with steep sides. Sharp edges
// are what give a surface large point-to-plane distances at r = 0.2 m (smooth random fields
// saturate near 3 cm because the 3D ball drops the neighbours far above or below q).
double Cobbles(double x, double y, double height_m, uint64_t seed) {
  const double cell = 0.2;
  const int64_t cx = static_cast<int64_t>(std::floor(x / cell));
  const int64_t cy = static_cast<int64_t>(std::floor(y / cell));
  double best = 0.0;
  for (int64_t j = cy - 1; j <= cy + 1; ++j) {
    for (int64_t i = cx - 1; i <= cx + 1; ++i) {
      const uint64_t h = Mix64(Mix64(static_cast<uint64_t>(i) ^ seed) + static_cast<uint64_t>(j));
      auto unit = [&](int k) { return static_cast<double>((Mix64(h + k) >> 11)) * 0x1.0p-53; };
      if (unit(0) > 0.9) continue;
      const double rx = (i + unit(1)) * cell, ry = (j + unit(2)) * cell;
      const double radius = 0.05 + 0.04 * unit(3);
      const double height = height_m * (0.5 + 0.5 * unit(4));
      const double dist = std::hypot(x - rx, y - ry);
      if (dist >= radius) continue;
      const double q = dist / radius;
      const double z = height * Smoothstep(radius, radius - 0.02, dist) * (1.0 - 0.35 * q * q);
      best = std::max(best, z);
    }
  }
  return best;
}

// Roughness detail (m) of one surface at (x, y); `lateral_m` is the signed offset from the
// trail's centreline and `s_m` the arc length (ruts follow the wheel tracks).
double Detail(Surface surface, const WorldOptions& o, double x, double y, double lateral_m,
              double s_m, uint64_t seed, double* rockness) {
  // Each surface: a smooth relief plus a near-white "grain" (lattice noise with a 7 cm
  // spacing) whose amplitude sets its point-to-plane roughness (smooth fields saturate near
  // 3 cm at r = 0.2 m; grain does not).
  const double grain = ValueNoise(x / 0.07, y / 0.07, seed + 50);
  // Relief: a fractal over wavelengths 4 m .. 0.5 m with gain 0.6 per octave (a road-like
  // spectrum, so the body's vertical acceleration grows with speed).
  const double relief = FractalNoise(x, y, 4.0, 4, 0.6, seed + 60);
  switch (surface) {
    case Surface::kTrail:
      return o.trail_relief_m * relief + o.trail_amplitude_m * grain;
    case Surface::kGravel:
      return 0.6 * o.patch_relief_m * relief + o.gravel_amplitude_m * grain;
    case Surface::kRuts: {
      // Two wheel tracks (grooves at +-0.7 m) in rough mud.
      const double track = std::abs(std::abs(lateral_m) - 0.7) / 0.22;
      const double depth = 0.75 + 0.25 * ValueNoise(s_m / 4.0, 0.5, seed + 401);
      return -o.rut_depth_m * std::exp(-track * track) * depth + o.patch_relief_m * relief +
             o.ruts_amplitude_m * grain;
    }
    case Surface::kRocks: {
      const double r = Cobbles(x, y, o.rocks_amplitude_m, seed + 500);
      if (rockness) *rockness = std::min(1.0, r / std::max(o.rocks_amplitude_m, 1e-6));
      return 1.2 * o.patch_relief_m * relief + r + 0.06 * grain;
    }
    case Surface::kGrass:
      return o.grass_relief_m * relief + o.grass_amplitude_m * grain;
  }
  return 0.0;
}

Rgb Colour(Surface surface, double x, double y, double rockness, uint64_t seed) {
  switch (surface) {
    case Surface::kTrail:
      return kDirt;
    case Surface::kGravel:
      return kGravel;
    case Surface::kRuts:
      return kMud;
    case Surface::kRocks:
      return kRock * (0.8 + 0.6 * rockness);
    case Surface::kGrass: {
      const double dry = Smoothstep(-0.3, 0.5, FractalNoise(x, y, 6.0, 2, 0.5, seed + 600));
      return kGrass + dry * (kDryGrass - kGrass);
    }
  }
  return kGrass;
}

}  // namespace

const char* SurfaceName(Surface surface) {
  switch (surface) {
    case Surface::kTrail:
      return "trail";
    case Surface::kGravel:
      return "gravel";
    case Surface::kRuts:
      return "ruts";
    case Surface::kRocks:
      return "rocks";
    case Surface::kGrass:
      return "grass";
  }
  return "?";
}

double World::FarHeight(double x, double y) const {
  double gx = std::clamp((x - fx0_) / fcell_, 0.0, fnx_ - 1.001);
  double gy = std::clamp((y - fy0_) / fcell_, 0.0, fny_ - 1.001);
  const int ix = static_cast<int>(gx), iy = static_cast<int>(gy);
  const double fx = gx - ix, fy = gy - iy;
  const float* p = &far_height_[static_cast<size_t>(iy) * fnx_ + ix];
  const double a = p[0] + fx * (p[1] - p[0]);
  const double b = p[fnx_] + fx * (p[fnx_ + 1] - p[fnx_]);
  return a + fy * (b - a);
}

const World::Tile* World::TileAt(int ix, int iy, int* lx, int* ly) const {
  if (ix < 0 || iy < 0 || ix >= ntx_ * kTileCells + 1 || iy >= nty_ * kTileCells + 1) {
    return nullptr;
  }
  const int tx = std::min(ix / kTileCells, ntx_ - 1), ty = std::min(iy / kTileCells, nty_ - 1);
  const Tile& tile = tiles_[static_cast<size_t>(ty) * ntx_ + tx];
  if (tile.height.empty()) return nullptr;
  *lx = ix - tx * kTileCells;
  *ly = iy - ty * kTileCells;
  return &tile;
}

float World::LatticeHeight(int ix, int iy) const {
  int lx, ly;
  const Tile* t = TileAt(ix, iy, &lx, &ly);
  return t ? t->height[static_cast<size_t>(ly) * kTileStride + lx]
           : std::numeric_limits<float>::quiet_NaN();
}

Surface World::LatticeSurface(int ix, int iy) const {
  int lx, ly;
  const Tile* t = TileAt(ix, iy, &lx, &ly);
  return t ? static_cast<Surface>(t->surface[static_cast<size_t>(ly) * kTileStride + lx])
           : Surface::kGrass;
}

size_t World::num_cells() const {
  size_t n = 0;
  for (const Tile& t : tiles_) n += t.height.size();
  return n;
}

bool World::InFineGrid(double x, double y) const {
  const double gx = (x - x0_) * inv_cell_, gy = (y - y0_) * inv_cell_;
  if (!(gx >= 0.0 && gy >= 0.0 && gx < max_gx_ && gy < max_gy_)) return false;
  int lx, ly;
  return TileAt(static_cast<int>(gx), static_cast<int>(gy), &lx, &ly) != nullptr;
}

Eigen::Vector3f World::Albedo(double x, double y) const {
  const double gx = (x - x0_) * inv_cell_, gy = (y - y0_) * inv_cell_;
  if (gx >= 0.0 && gy >= 0.0 && gx < max_gx_ && gy < max_gy_) {
    int lx, ly;
    const int ix = static_cast<int>(gx), iy = static_cast<int>(gy);
    const Tile* t = TileAt(ix, iy, &lx, &ly);
    if (t) {
      const float fx = static_cast<float>(gx - ix), fy = static_cast<float>(gy - iy);
      const uint8_t* p = &t->albedo[(static_cast<size_t>(ly) * kTileStride + lx) * 3];
      const size_t row = kTileStride * 3;
      Eigen::Vector3f c;
      for (int k = 0; k < 3; ++k) {
        const float a = p[k] + fx * (p[3 + k] - p[k]);
        const float b = p[row + k] + fx * (p[row + 3 + k] - p[row + k]);
        c[k] = (a + fy * (b - a)) * (1.0f / 255.0f);
      }
      return c;
    }
  }
  const double fgx = std::clamp((x - fx0_) / fcell_, 0.0, fnx_ - 1.001);
  const double fgy = std::clamp((y - fy0_) / fcell_, 0.0, fny_ - 1.001);
  const int ix = static_cast<int>(fgx), iy = static_cast<int>(fgy);
  const float fx = static_cast<float>(fgx - ix), fy = static_cast<float>(fgy - iy);
  const uint8_t* p = &far_albedo_[(static_cast<size_t>(iy) * fnx_ + ix) * 3];
  const size_t row = static_cast<size_t>(fnx_) * 3;
  Eigen::Vector3f c;
  for (int k = 0; k < 3; ++k) {
    const float a = p[k] + fx * (p[3 + k] - p[k]);
    const float b = p[row + k] + fx * (p[row + 3 + k] - p[row + k]);
    c[k] = (a + fy * (b - a)) * (1.0f / 255.0f);
  }
  return c;
}

Eigen::Vector3d World::Normal(double x, double y) const {
  const double h = cell_;
  const double dzdx = (Height(x + h, y) - Height(x - h, y)) / (2.0 * h);
  const double dzdy = (Height(x, y + h) - Height(x, y - h)) / (2.0 * h);
  const double inv = 1.0 / std::sqrt(dzdx * dzdx + dzdy * dzdy + 1.0);
  return Eigen::Vector3d(-dzdx * inv, -dzdy * inv, inv);
}

Surface World::SurfaceAt(double x, double y) const {
  const int ix = static_cast<int>(std::lround((x - x0_) * inv_cell_));
  const int iy = static_cast<int>(std::lround((y - y0_) * inv_cell_));
  return LatticeSurface(ix, iy);
}

// GenerateWorld's steps, in order: the centreline, the far field (hills), the patch layout
// along the trail, the fine grid's tiles near the trail, off-trail blobs, then every tile's
// cells (in parallel; tiles are independent). A friend of World: it fills World's grids.
class WorldBuilder {
 public:
  WorldBuilder(const WorldOptions& o, uint64_t seed) : o_(o), seed_(seed) {}

  StatusOr<World> Build(const DrivePlan& plan) {
    TraceCentreline(plan);
    ROUGHLABEL_RETURN_IF_ERROR(BuildFarField());
    LayOutPatches();
    ROUGHLABEL_RETURN_IF_ERROR(PlanFineTiles());
    PlaceBlobs();
    FillFineTiles();
    return std::move(w_);
  }

 private:
  // What a fine-grid cell is made of.
  struct Cell {
    double height_m = 0.0;
    Rgb colour = Rgb::Zero();
    Surface label = Surface::kGrass;
  };
  // The centreline segments and blobs that can reach one tile, and its corner distances.
  struct TileNeighbourhood {
    int tx = 0, ty = 0;
    std::vector<const CentreSegment*> segments;
    std::vector<const Blob*> blobs;
    double d00 = 0.0, d10 = 0.0, d01 = 0.0, d11 = 0.0;
  };

  void TraceCentreline(const DrivePlan& plan);
  Status BuildFarField();
  void LayOutPatches();
  Status PlanFineTiles();
  void PlaceBlobs();
  void FillFineTiles();
  TileNeighbourhood Neighbourhood(int tile_index) const;
  Cell MakeCell(const TileNeighbourhood& n, int lx, int ly) const;
  double DistanceToTrail(double x, double y) const {
    double best = 1e300;
    for (const PathPoint& p : w_.trail_) best = std::min(best, std::hypot(x - p.x_m, y - p.y_m));
    return best;
  }

  const WorldOptions& o_;
  const uint64_t seed_;
  World w_;
  double min_x_ = 1e300, max_x_ = -1e300, min_y_ = 1e300, max_y_ = -1e300;
  std::vector<CentreSegment> centre_;
  double max_h_ = -1e300, min_h_ = 1e300;
  double tile_m_ = 0.0, half_diag_ = 0.0;
  std::vector<double> corner_distance_;  // at tile corners, (ntx + 1) x (nty + 1)
  std::vector<int> wanted_;              // fine tiles to fill
  std::vector<Blob> blobs_;
};

void WorldBuilder::TraceCentreline(const DrivePlan& plan) {
  w_.trail_ = ResamplePath(plan, 0.5);
  for (const PathPoint& p : w_.trail_) {
    min_x_ = std::min(min_x_, p.x_m);
    max_x_ = std::max(max_x_, p.x_m);
    min_y_ = std::min(min_y_, p.y_m);
    max_y_ = std::max(max_y_, p.y_m);
  }
  for (size_t i = 0; i + 1 < w_.trail_.size(); ++i) {
    CentreSegment c;
    c.a = {w_.trail_[i].x_m, w_.trail_[i].y_m};
    c.b = {w_.trail_[i + 1].x_m, w_.trail_[i + 1].y_m};
    c.s_a = w_.trail_[i].s_m;
    c.length = (c.b - c.a).norm();
    centre_.push_back(c);
  }
  if (centre_.empty()) {  // standing still: a single point
    CentreSegment c;
    c.a = c.b = {w_.trail_[0].x_m, w_.trail_[0].y_m};
    centre_.push_back(c);
  }
}

// Far grid: hills only.
Status WorldBuilder::BuildFarField() {
  World& w = w_;
  w.fcell_ = o_.far_cell_m;
  w.fx0_ = std::floor((min_x_ - o_.far_margin_m) / w.fcell_) * w.fcell_;
  w.fy0_ = std::floor((min_y_ - o_.far_margin_m) / w.fcell_) * w.fcell_;
  // Refuse before allocating: a long drive's bounding box can need more cells than memory.
  const double fnx = std::ceil((max_x_ + o_.far_margin_m - w.fx0_) / w.fcell_) + 2;
  const double fny = std::ceil((max_y_ + o_.far_margin_m - w.fy0_) / w.fcell_) + 2;
  if (!(fnx * fny <= static_cast<double>(o_.max_cells))) {
    return Status::Error("world: the drive's far field would need " + std::to_string(fnx * fny) +
                         " height-map cells, more than the limit " + std::to_string(o_.max_cells) +
                         "; shorten --duration_s");
  }
  w.fnx_ = static_cast<int>(fnx);
  w.fny_ = static_cast<int>(fny);
  w.far_height_.resize(static_cast<size_t>(w.fnx_) * w.fny_);
  w.far_albedo_.resize(w.far_height_.size() * 3);
  for (int iy = 0; iy < w.fny_; ++iy) {
    for (int ix = 0; ix < w.fnx_; ++ix) {
      const double x = w.fx0_ + ix * w.fcell_, y = w.fy0_ + iy * w.fcell_;
      const double h =
          o_.hill_amplitude_m * FractalNoise(x, y, o_.hill_wavelength_m, 3, 0.4, seed_ + 10);
      const size_t i = static_cast<size_t>(iy) * w.fnx_ + ix;
      w.far_height_[i] = static_cast<float>(h);
      max_h_ = std::max(max_h_, h);
      min_h_ = std::min(min_h_, h);
      const Rgb c = Colour(Surface::kGrass, x, y, 0.0, seed_) *
                    (1.0 + 0.15 * FractalNoise(x, y, 2.0, 2, 0.5, seed_ + 700));
      for (int k = 0; k < 3; ++k) w.far_albedo_[i * 3 + k] = ToByte(c[k]);
    }
  }
  return Status::Ok();
}

// Layout of the patches along the trail.
void WorldBuilder::LayOutPatches() {
  if (!o_.segments.empty()) {
    w_.segments_ = o_.segments;
  } else {
    const double s_total = w_.trail_.back().s_m;
    Rng rng = Rng::Stream(seed_, 77);
    const Surface kinds[3] = {Surface::kGravel, Surface::kRuts, Surface::kRocks};
    int order[3] = {0, 1, 2};
    int next = 3;
    double s = o_.first_patch_m;
    while (s < s_total) {
      if (next == 3) {  // a new shuffled round: every kind appears in every three patches
        for (int i = 2; i > 0; --i) std::swap(order[i], order[rng.Next() % (i + 1)]);
        next = 0;
      }
      const double length = rng.Uniform(o_.patch_min_m, o_.patch_max_m);
      w_.segments_.push_back({s, s + length, kinds[order[next++]]});
      s += length + rng.Uniform(o_.gap_min_m, o_.gap_max_m);
    }
  }
  std::sort(w_.segments_.begin(), w_.segments_.end(),
            [](const TrailSegment& a, const TrailSegment& b) { return a.begin_m < b.begin_m; });
}

// Fine grid: tiles within the margin of the trail.
Status WorldBuilder::PlanFineTiles() {
  World& w = w_;
  w.cell_ = o_.cell_m;
  w.inv_cell_ = 1.0 / o_.cell_m;
  tile_m_ = World::kTileCells * w.cell_;
  half_diag_ = tile_m_ * 0.7072;
  w.x0_ = std::floor((min_x_ - o_.margin_m) / tile_m_) * tile_m_;
  w.y0_ = std::floor((min_y_ - o_.margin_m) / tile_m_) * tile_m_;
  w.ntx_ = static_cast<int>(std::ceil((max_x_ + o_.margin_m - w.x0_) / tile_m_));
  w.nty_ = static_cast<int>(std::ceil((max_y_ + o_.margin_m - w.y0_) / tile_m_));
  w.max_gx_ = w.ntx_ * World::kTileCells;
  w.max_gy_ = w.nty_ * World::kTileCells;
  // Refuse before allocating the tile table: a bounding box 100 times larger than the cell
  // limit cannot hold few enough wanted tiles to pass the check below.
  const int64_t tiles = static_cast<int64_t>(w.ntx_) * w.nty_;
  const int64_t tile_cells = static_cast<int64_t>(World::kTileStride) * World::kTileStride;
  if (!(w.ntx_ > 0 && w.nty_ > 0) || tiles > 100 * (o_.max_cells / tile_cells + 1)) {
    return Status::Error("world: the drive's fine height map would cover " + std::to_string(tiles) +
                         " tiles; shorten --duration_s, coarsen "
                         "--world_cell_m or narrow --world_margin_m");
  }
  w.tiles_.resize(static_cast<size_t>(tiles));
  // Distance to the trail at tile corners (shared by neighbouring tiles, so the bilinear
  // interpolation in MakeCell is continuous across tile edges).
  corner_distance_.resize(static_cast<size_t>(w.ntx_ + 1) * (w.nty_ + 1));
  for (int ty = 0; ty <= w.nty_; ++ty) {
    for (int tx = 0; tx <= w.ntx_; ++tx) {
      corner_distance_[static_cast<size_t>(ty) * (w.ntx_ + 1) + tx] =
          DistanceToTrail(w.x0_ + tx * tile_m_, w.y0_ + ty * tile_m_);
    }
  }
  for (int ty = 0; ty < w.nty_; ++ty) {
    for (int tx = 0; tx < w.ntx_; ++tx) {
      const double cx = w.x0_ + (tx + 0.5) * tile_m_, cy = w.y0_ + (ty + 0.5) * tile_m_;
      // One ring of tiles beyond the margin, where the detail has tapered to zero, so that
      // the fine grid meets the far field without a step.
      if (DistanceToTrail(cx, cy) <= o_.margin_m + half_diag_ + tile_m_) {
        wanted_.push_back(ty * w.ntx_ + tx);
      }
    }
  }
  const int64_t cells =
      static_cast<int64_t>(wanted_.size()) * World::kTileStride * World::kTileStride;
  if (cells > o_.max_cells) {
    return Status::Error("world: the drive needs " + std::to_string(cells) +
                         " fine height-map cells, more than the limit " +
                         std::to_string(o_.max_cells) +
                         "; shorten --duration_s, coarsen --world_cell_m or narrow "
                         "--world_margin_m");
  }
  return Status::Ok();
}

// Off-trail blobs of gravel and rocks.
void WorldBuilder::PlaceBlobs() {
  Rng rng = Rng::Stream(seed_, 78);
  const double area_ha = wanted_.size() * tile_m_ * tile_m_ / 1e4;
  const int count = static_cast<int>(std::lround(area_ha * o_.offtrail_patches_per_ha));
  for (int i = 0; i < count; ++i) {
    const int tile = wanted_[rng.Next() % wanted_.size()];
    const int tx = tile % w_.ntx_, ty = tile / w_.ntx_;
    Blob b;
    b.centre = {w_.x0_ + (tx + rng.Uniform()) * tile_m_, w_.y0_ + (ty + rng.Uniform()) * tile_m_};
    b.radius_m = rng.Uniform(1.5, 5.0);
    b.surface = rng.Bernoulli(0.5) ? Surface::kGravel : Surface::kRocks;
    if (DistanceToTrail(b.centre.x(), b.centre.y()) < o_.trail_half_width_m + b.radius_m + 1.0) {
      continue;
    }
    blobs_.push_back(b);
  }
}

WorldBuilder::TileNeighbourhood WorldBuilder::Neighbourhood(int tile_index) const {
  TileNeighbourhood n;
  n.tx = tile_index % w_.ntx_;
  n.ty = tile_index / w_.ntx_;
  const double reach = o_.trail_half_width_m + 1.5;
  const double cx = w_.x0_ + (n.tx + 0.5) * tile_m_, cy = w_.y0_ + (n.ty + 0.5) * tile_m_;
  for (const CentreSegment& c : centre_) {
    const double d = std::hypot(cx - c.a.x(), cy - c.a.y()) - c.length;
    if (d <= reach + half_diag_ + 0.1) n.segments.push_back(&c);
  }
  for (const Blob& b : blobs_) {
    if (std::hypot(cx - b.centre.x(), cy - b.centre.y()) <= b.radius_m * 1.4 + half_diag_) {
      n.blobs.push_back(&b);
    }
  }
  const double* cd = &corner_distance_[static_cast<size_t>(n.ty) * (w_.ntx_ + 1) + n.tx];
  n.d00 = cd[0];
  n.d10 = cd[1];
  n.d01 = cd[w_.ntx_ + 1];
  n.d11 = cd[w_.ntx_ + 2];
  return n;
}

WorldBuilder::Cell WorldBuilder::MakeCell(const TileNeighbourhood& n, int lx, int ly) const {
  const double hw = o_.trail_half_width_m;
  const double reach = hw + 1.5;  // beyond this the trail and its patches do not matter
  const int ix = n.tx * World::kTileCells + lx, iy = n.ty * World::kTileCells + ly;
  const double x = w_.x0_ + ix * w_.cell_, y = w_.y0_ + iy * w_.cell_;
  // Nearest centreline point (exact over the segments that can be within reach).
  double d = 1e300, s = 0.0, lateral = 0.0;
  const Eigen::Vector2d q(x, y);
  for (const CentreSegment* c : n.segments) {
    const Eigen::Vector2d ab = c->b - c->a;
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((q - c->a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d foot = c->a + u * ab;
    const double dist = (q - foot).norm();
    if (dist < d) {
      d = dist;
      s = c->s_a + u * c->length;
      const Eigen::Vector2d dir =
          len2 > 0.0 ? Eigen::Vector2d(ab / std::sqrt(len2)) : Eigen::Vector2d(1.0, 0.0);
      lateral = dir.x() * (q.y() - foot.y()) - dir.y() * (q.x() - foot.x());
    }
  }
  // Taper the detail to zero at the margin (it is zero where a tile borders the far field:
  // those tiles' points lie beyond margin + 0.29 tile).
  const double fx = static_cast<double>(lx) / World::kTileCells;
  const double fy = static_cast<double>(ly) / World::kTileCells;
  const double d_coarse =
      (1 - fy) * ((1 - fx) * n.d00 + fx * n.d10) + fy * ((1 - fx) * n.d01 + fx * n.d11);
  const double taper = Smoothstep(o_.margin_m, std::max(0.5 * o_.margin_m, o_.margin_m - 8.0),
                                  std::min(d, d_coarse));
  // Weights: trail, patch on the trail, off-trail blob.
  const double w_trail = Smoothstep(hw + 0.5, hw - 0.3, d);
  double w_patch = 0.0;
  Surface patch = Surface::kTrail;
  if (d < reach && !w_.segments_.empty()) {
    auto it =
        std::upper_bound(w_.segments_.begin(), w_.segments_.end(), s,
                         [](double value, const TrailSegment& seg) { return value < seg.begin_m; });
    if (it != w_.segments_.begin()) {
      const TrailSegment& seg = *(it - 1);
      if (s < seg.end_m) {
        patch = seg.surface;
        w_patch = std::min(Smoothstep(seg.begin_m, seg.begin_m + 1.5, s),
                           Smoothstep(seg.end_m, seg.end_m - 1.5, s)) *
                  Smoothstep(hw + 1.2, hw + 0.2, d);
      }
    }
  }
  double w_blob = 0.0;
  Surface blob = Surface::kGravel;
  for (const Blob* b : n.blobs) {
    const double r = b->radius_m * (1.0 + 0.3 * FractalNoise(x, y, 2.5, 2, 0.5, seed_ + 800));
    const double wb = Smoothstep(r, r - 0.8, (q - b->centre).norm());
    if (wb > w_blob) {
      w_blob = wb;
      blob = b->surface;
    }
  }
  double detail = 0.0;
  Cell cell;
  Rgb& colour = cell.colour;
  if (w_trail < 1.0) {
    detail = Detail(Surface::kGrass, o_, x, y, lateral, s, seed_, nullptr);
    colour = Colour(Surface::kGrass, x, y, 0.0, seed_);
  }
  if (w_trail > 0.0) {
    const double dt =
        Detail(Surface::kTrail, o_, x, y, lateral, s, seed_, nullptr) - o_.trail_depression_m;
    detail += w_trail * (dt - detail);
    colour += w_trail * (kDirt - colour);
  }
  if (w_patch > 0.0) {
    double rk = 0.0;
    const double dp = Detail(patch, o_, x, y, lateral, s, seed_, &rk) - o_.trail_depression_m;
    detail += w_patch * (dp - detail);
    colour += w_patch * (Colour(patch, x, y, rk, seed_) - colour);
  }
  if (w_blob > 0.0) {
    double rk = 0.0;
    const double db = Detail(blob, o_, x, y, lateral, s, seed_, &rk);
    detail += w_blob * (db - detail);
    colour += w_blob * (Colour(blob, x, y, rk, seed_) - colour);
  }
  if (w_blob > 0.5) {
    cell.label = blob;
  } else if (w_patch > 0.5) {
    cell.label = patch;
  } else if (w_trail > 0.5) {
    cell.label = Surface::kTrail;
  }
  // Texture: large-scale shading variation and per-cell grain (stones, clumps).
  const double grain =
      (cell.label == Surface::kGravel || cell.label == Surface::kRocks) ? 0.3 : 0.2;
  colour *= (1.0 + 0.18 * FractalNoise(x, y, 1.2, 2, 0.5, seed_ + 900)) *
            (1.0 + grain * LatticeValue(ix, iy, seed_ + 901));
  cell.height_m = w_.FarHeight(x, y) + taper * detail;
  return cell;
}

void WorldBuilder::FillFineTiles() {
  max_h_ = std::max(max_h_, 0.0);
  // Tiles are independent: split them between threads (the result does not depend on it).
  const int threads = ParallelWorkers(wanted_.size(), std::max(1, o_.threads), 1);
  std::vector<double> thread_max(threads, max_h_), thread_min(threads, min_h_);
  ParallelFor(wanted_.size(), threads, 1, [&](int thread, size_t begin, size_t end) {
    for (size_t wi = begin; wi < end; ++wi) {
      const int tile_index = wanted_[wi];
      const TileNeighbourhood n = Neighbourhood(tile_index);
      World::Tile& tile = w_.tiles_[tile_index];
      const size_t cells = static_cast<size_t>(World::kTileStride) * World::kTileStride;
      tile.height.resize(cells);
      tile.albedo.resize(cells * 3);
      tile.surface.resize(cells);
      for (int ly = 0; ly < World::kTileStride; ++ly) {
        for (int lx = 0; lx < World::kTileStride; ++lx) {
          const Cell cell = MakeCell(n, lx, ly);
          const size_t i = static_cast<size_t>(ly) * World::kTileStride + lx;
          tile.height[i] = static_cast<float>(cell.height_m);
          for (int k = 0; k < 3; ++k) tile.albedo[i * 3 + k] = ToByte(cell.colour[k]);
          tile.surface[i] = static_cast<uint8_t>(cell.label);
          thread_max[thread] = std::max(thread_max[thread], cell.height_m);
          thread_min[thread] = std::min(thread_min[thread], cell.height_m);
        }
      }
    }
  });
  for (int i = 0; i < threads; ++i) {
    max_h_ = std::max(max_h_, thread_max[i]);
    min_h_ = std::min(min_h_, thread_min[i]);
  }
  w_.max_height_ = max_h_;
  w_.min_height_ = min_h_;
}

StatusOr<World> GenerateWorld(const WorldOptions& o, const DrivePlan& plan, uint64_t seed) {
  if (plan.size() < 2) return Status::Error("world: the planned drive is empty");
  if (!(o.cell_m > 0.0) || !(o.far_cell_m > 0.0) || o.margin_m < 1.0) {
    return Status::Error("world: --world_cell_m must be positive and --world_margin_m >= 1");
  }
  return WorldBuilder(o, seed).Build(plan);
}

Status WorldOptions::Check() const {
  ROUGHLABEL_CHECK_FIELD(Positive(cell_m) && cell_m <= 0.2, "cell_m", "in (0, 0.2] m", cell_m);
  ROUGHLABEL_CHECK_FIELD(InRange(margin_m, 1.0, 1000.0), "margin_m", "in [1, 1000] m", margin_m);
  ROUGHLABEL_RETURN_IF_ERROR(
      AllInRange({{"far_cell_m", far_cell_m, cell_m, 100, "m"},
                  {"far_margin_m", far_margin_m, 0, 10000, "m", true},
                  {"hill_wavelength_m", hill_wavelength_m, 0, 1e5, "m", true},
                  {"trail_half_width_m", trail_half_width_m, 0, 100, "m", true},
                  {"trail_depression_m", trail_depression_m, -10, 10, "m"},
                  {"offtrail_patches_per_ha", offtrail_patches_per_ha, 0, 1e4, "per ha"}}));
  // Heights beyond 100 m (hills) and 10 m (surface detail) are no terrain a vehicle drives;
  // 1e300 overflowed the renderer.
  return AllInRange({{"hill_amplitude_m", hill_amplitude_m, 0, 100, "m"},
                     {"trail_amplitude_m", trail_amplitude_m, 0, 10, "m"},
                     {"gravel_amplitude_m", gravel_amplitude_m, 0, 10, "m"},
                     {"ruts_amplitude_m", ruts_amplitude_m, 0, 10, "m"},
                     {"rut_depth_m", rut_depth_m, 0, 10, "m"},
                     {"rocks_amplitude_m", rocks_amplitude_m, 0, 10, "m"},
                     {"grass_amplitude_m", grass_amplitude_m, 0, 10, "m"},
                     {"trail_relief_m", trail_relief_m, 0, 10, "m"},
                     {"patch_relief_m", patch_relief_m, 0, 10, "m"},
                     {"grass_relief_m", grass_relief_m, 0, 10, "m"}});
}

}  // namespace roughlabel::sim
