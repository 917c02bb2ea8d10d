#include "roughlabel/sim/truth.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "roughlabel/pointcloud/roughness.h"

namespace roughlabel::sim {

int RoughnessClass(double d) {
  const int c = pointcloud::P2PClass(d);  // Table 3.2, shared with `label --p2p`
  return c < 0 ? kNoInformationClass : c;
}

TerrainRoughness::TerrainRoughness(const World& world, double radius_m)
    : world_(world),
      radius_m_(radius_m),
      reach_(static_cast<int>(std::ceil(radius_m / world.cell_m()))),
      width_(world.lattice_width()),
      height_(world.lattice_height()) {
  const int tiles_x = (width_ - 1) / World::kTileCells + 1;
  const int tiles_y = (height_ - 1) / World::kTileCells + 1;
  cache_.resize(static_cast<size_t>(tiles_x) * tiles_y);
}

float TerrainRoughness::AtLattice(int ix, int iy) {
  if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) {
    return std::numeric_limits<float>::quiet_NaN();
  }
  const int tiles_x = (width_ - 1) / World::kTileCells + 1;
  const int tx = ix / World::kTileCells, ty = iy / World::kTileCells;
  std::vector<float>& tile = cache_[static_cast<size_t>(ty) * tiles_x + tx];
  if (tile.empty()) tile.assign(World::kTileCells * World::kTileCells, -1.0f);
  float& value =
      tile[(iy - ty * World::kTileCells) * World::kTileCells + (ix - tx * World::kTileCells)];
  if (value == -1.0f) value = Compute(ix, iy);
  return value;
}

float TerrainRoughness::At(double x, double y) {
  const int ix = static_cast<int>(std::lround((x - world_.x0()) / world_.cell_m()));
  const int iy = static_cast<int>(std::lround((y - world_.y0()) / world_.cell_m()));
  return AtLattice(ix, iy);
}

float TerrainRoughness::Compute(int ix, int iy) const {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float hq = world_.LatticeHeight(ix, iy);
  if (!std::isfinite(hq)) return nan;
  const double cell = world_.cell_m();
  const Eigen::Vector3d q(0.0, 0.0, hq);  // coordinates relative to the query's xy
  const double r2 = radius_m_ * radius_m_;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  int count = 0;
  for (int dy = -reach_; dy <= reach_; ++dy) {
    for (int dx = -reach_; dx <= reach_; ++dx) {
      if (dx == 0 && dy == 0) continue;  // the query point is excluded (CloudCompare)
      const double px = dx * cell, py = dy * cell;
      if (px * px + py * py > r2) continue;
      const float h = world_.LatticeHeight(ix + dx, iy + dy);
      if (!std::isfinite(h)) continue;
      const Eigen::Vector3d p(px, py, h);
      if ((p - q).squaredNorm() > r2) continue;
      sum += p;
      outer += p * p.transpose();
      ++count;
    }
  }
  if (count < 3) return nan;
  const Eigen::Vector3d centroid = sum / count;
  const Eigen::Matrix3d cov = outer / count - centroid * centroid.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  const Eigen::Vector3d normal = solver.eigenvectors().col(0);
  return static_cast<float>(std::abs(normal.dot(q - centroid)));
}

cv::Mat TruthClassImage(const cv::Mat& true_depth, const PinholeCamera& K,
                        const Eigen::Isometry3d& world_from_cam, int label_rows,
                        TerrainRoughness* roughness) {
  cv::Mat out(true_depth.size(), CV_8UC1, cv::Scalar(kNoInformationClass));
  const int first_row = std::max(0, true_depth.rows - label_rows);
  for (int v = first_row; v < true_depth.rows; ++v) {
    const float* depth = true_depth.ptr<float>(v);
    uint8_t* dst = out.ptr<uint8_t>(v);
    for (int u = 0; u < true_depth.cols; ++u) {
      const double z = depth[u];
      if (!std::isfinite(z)) continue;
      const Eigen::Vector3d p =
          world_from_cam * Eigen::Vector3d((u - K.cx) * z / K.fx, (v - K.cy) * z / K.fy, z);
      const float r = roughness->At(p.x(), p.y());
      if (std::isfinite(r)) dst[u] = static_cast<uint8_t>(RoughnessClass(r));
    }
  }
  return out;
}

}  // namespace roughlabel::sim
