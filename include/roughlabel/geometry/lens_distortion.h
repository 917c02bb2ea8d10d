// Lens distortion models of ROS CameraInfo and Kalibr (issue 18), on normalized image
// coordinates x = (X/Z, Y/Z) of a camera-frame point:
//   radtan ("plumb_bob", Kalibr "radtan"), D = k1 k2 p1 p2 [k3] (Brown-Conrady, OpenCV):
//     r² = x² + y²,  s = 1 + k1 r² + k2 r⁴ + k3 r⁶
//     x_d = s x + 2 p1 x y + p2 (r² + 2 x²),   y_d = s y + p1 (r² + 2 y²) + 2 p2 x y
//   rational_polynomial, D = k1 k2 p1 p2 k3 k4 k5 k6: s = (1 + k1 r² + k2 r⁴ + k3 r⁶) /
//     (1 + k4 r² + k5 r⁴ + k6 r⁶), the same tangential terms (OpenCV's 8-coefficient model)
//   equidistant ("equidistant", Kalibr "equidistant", OpenCV fisheye), D = k1 k2 k3 k4:
//     θ = atan(r),  θ_d = θ (1 + k1 θ² + k2 θ⁴ + k3 θ⁶ + k4 θ⁸),  x_d = (θ_d / r) x
// Pure maths on plain data; the raw pixel is K (x_d, 1).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "roughlabel/core/status.h"

namespace roughlabel::geometry {

enum class DistortionModel { kNone, kRadTan, kRationalPolynomial, kEquidistant };

struct LensDistortion {
  DistortionModel model = DistortionModel::kNone;
  std::vector<double> coeffs;  // as listed above; missing trailing ones are 0

  // All coefficients zero (or no model): a pinhole camera.
  bool IsIdentity() const;
  // Errors: a coefficient count the model does not take, a non-finite coefficient.
  Status Check() const;
};

// "plumb_bob" / "radtan" -> kRadTan, "rational_polynomial", "equidistant" / "fisheye" ->
// kEquidistant, "" / "none" / "pinhole" -> kNone; anything else is an error listing these.
StatusOr<DistortionModel> ParseDistortionModel(const std::string& name);
std::string DistortionModelName(DistortionModel model);  // "none", "plumb_bob", ...
// How many coefficients the model takes at most: 0, 5 (radtan), 8 (rational), 4 (equidistant).
size_t MaxDistortionCoeffs(DistortionModel model);

// x_d from x (the equations above).
Eigen::Vector2d Distort(const LensDistortion& lens, const Eigen::Vector2d& x);

// x with Distort(x) = x_d, by Newton's method from x_d (numeric 2x2 Jacobian), to 1e-12 or
// `max_iterations`. `converged` (optional) says whether it got there: it does not where the
// model folds over (far outside a real lens's field of view).
Eigen::Vector2d Undistort(const LensDistortion& lens, const Eigen::Vector2d& x_d,
                          bool* converged = nullptr, int max_iterations = 30);

}  // namespace roughlabel::geometry
