// Ground truth of the simulated session: the true point-to-plane roughness of the noise-free
// surface (SPEC §7: neighbours within r of q, q excluded, plane through their centroid with
// the normal of least variance, |distance of q|) evaluated on the height map's lattice, and
// the per-pixel class image of SPEC §11.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

#include "roughlabel/core/rig.h"
#include "roughlabel/sim/world.h"

namespace roughlabel::sim {

constexpr int kNoInformationClass = 4;
// Table 3.2 (pointcloud::P2PClass): [0, 0.04) -> 0, [0.04, 0.07) -> 1, [0.07, 0.09) -> 2,
// >= 0.09 -> 3; NaN -> kNoInformationClass.
int RoughnessClass(double distance_m);

// Point-to-plane roughness of the lattice points, computed on demand and cached.
class TerrainRoughness {
 public:
  TerrainRoughness(const World& world, double radius_m);
  // NaN outside the fine grid or with fewer than 3 neighbours.
  float AtLattice(int ix, int iy);
  float At(double x, double y);  // nearest lattice point

 private:
  float Compute(int ix, int iy) const;
  const World& world_;
  double radius_m_;
  int reach_;  // lattice steps covering the radius
  int width_, height_;
  std::vector<std::vector<float>> cache_;  // per tile, lazily allocated
};

// uint8 class image: the class of the true roughness at the ground point each pixel of the
// bottom `label_rows` rows sees (from the noise-free depth), kNoInformationClass elsewhere.
cv::Mat TruthClassImage(const cv::Mat& true_depth, const PinholeCamera& intrinsics,
                        const Eigen::Isometry3d& world_from_cam, int label_rows,
                        TerrainRoughness* roughness);

}  // namespace roughlabel::sim
