// The one camera model of every module (SPEC §2, §5): a rectified pinhole camera given by
// CameraInfo's projection matrix P = [fx 0 cx tx; 0 fy cy ty; 0 0 1 0] and the image size.
// Plain data: building it from a bag's CameraInfo or a rig file lives in io.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <sstream>
#include <string>

namespace roughlabel {

struct PinholeCamera {
  int width = 0;  // image size in pixels
  int height = 0;
  double fx = 0.0;  // focal lengths (px); fx = 0 means "unknown"
  double fy = 0.0;
  double cx = 0.0;  // principal point (px, 0-based, pixel centres at integers)
  double cy = 0.0;
  double tx = 0.0;  // P's fourth column (px·m): -fx·baseline for a right stereo camera, else 0
  double ty = 0.0;

  bool valid() const { return width > 0 && height > 0 && fx > 0.0 && fy > 0.0; }

  // The largest focal length a real camera has (px); the rig reader uses the same bound.
  static constexpr double kMaxFocalPx = 1e6;
  // Empty when the intrinsics are plausible: fx, fy in (0, kMaxFocalPx], cx in [-width,
  // 2 width], cy in [-height, 2 height], all finite; otherwise what is wrong.
  std::string Implausibility() const {
    auto number = [](double v) {
      std::ostringstream s;
      s << v;
      return s.str();
    };
    if (!(std::isfinite(fx) && fx > 0.0 && fx <= kMaxFocalPx && std::isfinite(fy) && fy > 0.0 &&
          fy <= kMaxFocalPx)) {
      return "focal lengths fx = " + number(fx) + ", fy = " + number(fy) +
             " px must be in (0, 1e6]";
    }
    if (!(std::isfinite(cx) && cx >= -width && cx <= 2.0 * width && std::isfinite(cy) &&
          cy >= -height && cy <= 2.0 * height)) {
      return "principal point (" + number(cx) + ", " + number(cy) + ") px is far outside the " +
             std::to_string(width) + "x" + std::to_string(height) + " image";
    }
    return "";
  }

  // P = [fx 0 cx tx; 0 fy cy ty; 0 0 1 0].
  Eigen::Matrix<double, 3, 4> Projection() const {
    Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();
    P(0, 0) = fx;
    P(1, 1) = fy;
    P(0, 2) = cx;
    P(1, 2) = cy;
    P(0, 3) = tx;
    P(1, 3) = ty;
    P(2, 2) = 1.0;
    return P;
  }

  // The camera of a CameraInfo-style P (its other entries are 0 for a rectified camera).
  static PinholeCamera FromProjection(const Eigen::Matrix<double, 3, 4>& P, int width, int height) {
    PinholeCamera c;
    c.width = width;
    c.height = height;
    c.fx = P(0, 0);
    c.fy = P(1, 1);
    c.cx = P(0, 2);
    c.cy = P(1, 2);
    c.tx = P(0, 3);
    c.ty = P(1, 3);
    return c;
  }

  // Pixel (u, v) of a camera-frame point with z > 0: u = (fx x + cx z + tx) / z (eq. 4.5).
  Eigen::Vector2d Project(const Eigen::Vector3d& x_cam) const {
    return Eigen::Vector2d((fx * x_cam.x() + cx * x_cam.z() + tx) / x_cam.z(),
                           (fy * x_cam.y() + cy * x_cam.z() + ty) / x_cam.z());
  }

  // The camera-frame point at depth z (m) seen at pixel (u, v): the inverse of Project.
  Eigen::Vector3d BackProject(double u, double v, double z) const {
    return Eigen::Vector3d((u - cx - tx / z) / fx * z, (v - cy - ty / z) / fy * z, z);
  }
};

}  // namespace roughlabel
