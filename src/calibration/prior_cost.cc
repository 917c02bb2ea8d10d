#include "roughlabel/calibration/prior_cost.h"

#include <ceres/manifold.h>
#include <ceres/product_manifold.h>

#include <algorithm>
#include <cmath>

namespace roughlabel::calibration {

ceres::Manifold* NewRigManifold() {
  return new ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>();
}

std::array<double, 6> RigSigmasFromTangentCovariance(const double* covariance_6x6) {
  std::array<double, 6> sigma{};
  for (int i = 0; i < 6; ++i) {
    sigma[i] = (i < 3 ? 2.0 : 1.0) * std::sqrt(std::max(0.0, covariance_6x6[i * 6 + i]));
  }
  return sigma;
}

}  // namespace roughlabel::calibration
