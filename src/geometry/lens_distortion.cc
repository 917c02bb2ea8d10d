#include "roughlabel/geometry/lens_distortion.h"

#include <Eigen/LU>
#include <cmath>

namespace roughlabel::geometry {
namespace {

double Coeff(const LensDistortion& lens, size_t i) {
  return i < lens.coeffs.size() ? lens.coeffs[i] : 0.0;
}

}  // namespace

size_t MaxDistortionCoeffs(DistortionModel model) {
  switch (model) {
    case DistortionModel::kNone:
      return 0;
    case DistortionModel::kRadTan:
      return 5;
    case DistortionModel::kRationalPolynomial:
      return 8;
    case DistortionModel::kEquidistant:
      return 4;
  }
  return 0;
}

bool LensDistortion::IsIdentity() const {
  if (model == DistortionModel::kNone) return true;
  for (double c : coeffs) {
    if (c != 0.0) return false;
  }
  return true;
}

Status LensDistortion::Check() const {
  const size_t max = MaxDistortionCoeffs(model);
  const size_t min = model == DistortionModel::kRadTan ? 4 : max;
  if (model != DistortionModel::kNone && (coeffs.size() < min || coeffs.size() > max)) {
    return Status::Error(
        "distortion model " + DistortionModelName(model) + " takes " +
        (min == max ? std::to_string(max) : std::to_string(min) + " or " + std::to_string(max)) +
        " coefficients, got " + std::to_string(coeffs.size()));
  }
  if (model == DistortionModel::kNone && !IsIdentity()) {
    return Status::Error("no distortion model, but non-zero coefficients");
  }
  for (double c : coeffs) {
    if (!std::isfinite(c)) return Status::Error("a distortion coefficient is not finite");
  }
  return Status::Ok();
}

StatusOr<DistortionModel> ParseDistortionModel(const std::string& name) {
  if (name.empty() || name == "none" || name == "pinhole") return DistortionModel::kNone;
  if (name == "plumb_bob" || name == "radtan") return DistortionModel::kRadTan;
  if (name == "rational_polynomial") return DistortionModel::kRationalPolynomial;
  if (name == "equidistant" || name == "fisheye") return DistortionModel::kEquidistant;
  return Status::Error("unknown distortion model '" + name +
                       "' (plumb_bob, radtan, rational_polynomial, equidistant, fisheye, none)");
}

std::string DistortionModelName(DistortionModel model) {
  switch (model) {
    case DistortionModel::kNone:
      return "none";
    case DistortionModel::kRadTan:
      return "plumb_bob";
    case DistortionModel::kRationalPolynomial:
      return "rational_polynomial";
    case DistortionModel::kEquidistant:
      return "equidistant";
  }
  return "?";
}

Eigen::Vector2d Distort(const LensDistortion& lens, const Eigen::Vector2d& x) {
  const double r2 = x.squaredNorm();
  switch (lens.model) {
    case DistortionModel::kNone:
      return x;
    case DistortionModel::kRadTan:
    case DistortionModel::kRationalPolynomial: {
      const double k1 = Coeff(lens, 0), k2 = Coeff(lens, 1), p1 = Coeff(lens, 2),
                   p2 = Coeff(lens, 3), k3 = Coeff(lens, 4);
      double s = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
      if (lens.model == DistortionModel::kRationalPolynomial) {
        s /= 1.0 + r2 * (Coeff(lens, 5) + r2 * (Coeff(lens, 6) + r2 * Coeff(lens, 7)));
      }
      const double xy = x.x() * x.y();
      return {s * x.x() + 2.0 * p1 * xy + p2 * (r2 + 2.0 * x.x() * x.x()),
              s * x.y() + p1 * (r2 + 2.0 * x.y() * x.y()) + 2.0 * p2 * xy};
    }
    case DistortionModel::kEquidistant: {
      const double r = std::sqrt(r2);
      if (r < 1e-15) return x;
      const double t = std::atan(r), t2 = t * t;
      const double td =
          t * (1.0 + t2 * (Coeff(lens, 0) +
                           t2 * (Coeff(lens, 1) + t2 * (Coeff(lens, 2) + t2 * Coeff(lens, 3)))));
      return x * (td / r);
    }
  }
  return x;
}

Eigen::Vector2d Undistort(const LensDistortion& lens, const Eigen::Vector2d& x_d, bool* converged,
                          int max_iterations) {
  Eigen::Vector2d x = x_d;
  bool done = lens.IsIdentity();
  for (int it = 0; it < max_iterations && !done; ++it) {
    const Eigen::Vector2d f = Distort(lens, x) - x_d;
    if (f.norm() < 1e-12) {
      done = true;
      break;
    }
    // Central differences: the models are smooth, h = 1e-7 gives ~1e-9 relative accuracy,
    // enough for Newton's quadratic phase.
    constexpr double h = 1e-7;
    Eigen::Matrix2d J;
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d e = Eigen::Vector2d::Zero();
      e[k] = h;
      J.col(k) = (Distort(lens, x + e) - Distort(lens, x - e)) / (2.0 * h);
    }
    if (!(std::fabs(J.determinant()) > 1e-12)) break;  // the model folds here
    x -= J.inverse() * f;
    if (!x.allFinite()) break;
  }
  if (converged != nullptr) *converged = done || (Distort(lens, x) - x_d).norm() < 1e-9;
  return x;
}

}  // namespace roughlabel::geometry
