// Ceres cost functions of the calibration factor graph (SPEC §8). Parameter blocks:
//   pose[3]      planar robot pose (x, y, θ) in the dead-reckoning frame at a keyframe time
//   rig[7]       robot_from_cam: Eigen quaternion (x, y, z, w) then the camera position in
//                the robot frame (m); manifold ProductManifold<EigenQuaternionManifold,
//                EuclideanManifold<3>>. cam_from_robot (SPEC §1) is its inverse.
//   offset[1]    time_offset_s: t_imu = t_cam + time_offset_s (SPEC §1)
//   landmark[3]  a point in the dead-reckoning frame (z up, robot origin at z = 0)
//   motion[2]    odometry speed scale (true speed = scale * measured) and gyro yaw-rate bias
//                (true yaw rate = measured - bias), rad/s
//   tilt[3]      the body's height z (m) and tilt (roll, pitch, rad) at a keyframe time: the
//                robot's attitude is R = Rz(θ) Ry(pitch) Rx(roll) (roll and pitch from the
//                suspension and the terrain, which a planar model would fold into θ and the
//                time offset), its origin at (x, y, z)
//   tilt_bias[2] gyro roll- and pitch-rate biases (rad/s)
// Every residual is whitened (divided by its standard deviation).
#pragma once

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>

#include "roughlabel/calibration/propagation.h"
#include "roughlabel/core/camera.h"

namespace roughlabel::calibration {

// Where the camera of frame k was when it took its image: the frame's camera stamp t_k plus
// the time offset gives its IMU time; the pose there is the keyframe pose (at the fixed IMU
// time `keyframe_imu_time_s`) composed with the dead-reckoned increment between the two times,
// scaled by the speed scale and corrected by the yaw-rate bias (SPEC §8). The body tilt is
// carried over the same interval by the integrated roll and pitch rates (Euler kinematics to
// first order in the tilt: d roll/dt = ω_x + pitch ω_z, d pitch/dt = ω_y - roll ω_z).
struct FrameTiming {
  const DeadReckoningTable* dr = nullptr;
  double frame_stamp_s = 0.0;        // camera clock
  double keyframe_imu_time_s = 0.0;  // IMU clock, where the keyframe pose variable lives
};

// A world point in the frame of a robot at (x, y, z) with attitude Rz(θ) Ry(pitch) Rx(roll):
// R^T (p_world - origin).
template <typename T>
Eigen::Matrix<T, 3, 1> WorldToRobot(const T& x, const T& y, const T& z, const T& theta,
                                    const T& roll, const T& pitch, const T* p_world) {
  const T c = cos(theta), s = sin(theta);
  const T ex = p_world[0] - x, ey = p_world[1] - y, ez = p_world[2] - z;
  const T ax = c * ex + s * ey, ay = -s * ex + c * ey;  // Rz^T
  const T cp = cos(pitch), sp = sin(pitch);
  const T bx = cp * ax - sp * ez, bz = sp * ax + cp * ez;  // Ry^T
  const T cr = cos(roll), sr = sin(roll);
  return Eigen::Matrix<T, 3, 1>(bx, cr * ay + sr * bz, -sr * ay + cr * bz);  // Rx^T
}

// The landmark in the camera's optical frame at the frame's true time.
template <typename T>
Eigen::Matrix<T, 3, 1> LandmarkInCamera(const FrameTiming& timing, const T* pose, const T* rig,
                                        const T* offset, const T* landmark, const T* motion,
                                        const T* tilt) {
  // Increment from the keyframe time to the frame's IMU time along the dead-reckoned path.
  const double t0 = timing.keyframe_imu_time_s;
  const T t = timing.frame_stamp_s + offset[0];
  double x0, y0, th0;
  timing.dr->PoseAt(t0, &x0, &y0, &th0);
  T x1, y1, th1;
  timing.dr->PoseAt(t, &x1, &y1, &th1);
  T dx, dy, dth;
  RelativePose(T(x0), T(y0), T(th0), x1, y1, th1, &dx, &dy, &dth);
  dx *= motion[0];
  dy *= motion[0];
  dth -= motion[1] * (t - t0);
  T xr, yr, thr;
  ComposePose(pose[0], pose[1], pose[2], dx, dy, dth, &xr, &yr, &thr);
  const Eigen::Matrix<T, 3, 1> w = timing.dr->GyroIntegralAt(t) - timing.dr->GyroIntegralAt(T(t0));
  const T roll = tilt[1] + w.x() + tilt[2] * w.z();
  const T pitch = tilt[2] + w.y() - tilt[1] * w.z();
  const T z = tilt[0] - tilt[2] * dx;  // climbing along the pitched heading
  // World -> robot -> camera.
  const Eigen::Matrix<T, 3, 1> p_robot = WorldToRobot(xr, yr, z, thr, roll, pitch, landmark);
  const Eigen::Map<const Eigen::Quaternion<T>> robot_from_cam_q(rig);
  const Eigen::Map<const Eigen::Matrix<T, 3, 1>> cam_position(rig + 4);
  return robot_from_cam_q.conjugate() * (p_robot - cam_position);
}

// Reprojection of a landmark into an observing frame, 2 residuals in units of sigma_px.
class ReprojectionCost {
 public:
  ReprojectionCost(const FrameTiming& timing, const PinholeCamera& camera,
                   const Eigen::Vector2d& pixel, double sigma_px)
      : timing_(timing), camera_(camera), pixel_(pixel), sigma_px_(sigma_px) {}

  template <typename T>
  bool operator()(const T* pose, const T* rig, const T* offset, const T* landmark, const T* motion,
                  const T* tilt, T* residual) const {
    const Eigen::Matrix<T, 3, 1> pc =
        LandmarkInCamera(timing_, pose, rig, offset, landmark, motion, tilt);
    if (!(ScalarValue(pc.z()) > 1e-6)) return false;  // behind the camera
    const T u = (camera_.fx * pc.x() + camera_.cx * pc.z() + camera_.tx) / pc.z();
    const T v = (camera_.fy * pc.y() + camera_.cy * pc.z() + camera_.ty) / pc.z();
    residual[0] = (u - pixel_.x()) / sigma_px_;
    residual[1] = (v - pixel_.y()) / sigma_px_;
    return true;
  }

  static ceres::CostFunction* Create(const FrameTiming& timing, const PinholeCamera& camera,
                                     const Eigen::Vector2d& pixel, double sigma_px) {
    return new ceres::AutoDiffCostFunction<ReprojectionCost, 2, 3, 7, 1, 3, 2, 3>(
        new ReprojectionCost(timing, camera, pixel, sigma_px));
  }

 private:
  FrameTiming timing_;
  PinholeCamera camera_;
  Eigen::Vector2d pixel_;
  double sigma_px_;
};

// Standard deviation of a stereo depth measurement: sigma0 + k z² (stereo: k = σ_disp/(f b)).
inline double DepthSigma(double depth_m, double sigma0_m, double per_m2) {
  return sigma0_m + per_m2 * depth_m * depth_m;
}

// Depth of an observation (z in the optical frame) against the depth image, 1 residual.
class DepthCost {
 public:
  DepthCost(const FrameTiming& timing, double depth_m, double sigma_m)
      : timing_(timing), depth_m_(depth_m), sigma_m_(sigma_m) {}

  template <typename T>
  bool operator()(const T* pose, const T* rig, const T* offset, const T* landmark, const T* motion,
                  const T* tilt, T* residual) const {
    const Eigen::Matrix<T, 3, 1> pc =
        LandmarkInCamera(timing_, pose, rig, offset, landmark, motion, tilt);
    residual[0] = (pc.z() - depth_m_) / sigma_m_;
    return true;
  }

  static ceres::CostFunction* Create(const FrameTiming& timing, double depth_m, double sigma_m) {
    return new ceres::AutoDiffCostFunction<DepthCost, 1, 3, 7, 1, 3, 2, 3>(
        new DepthCost(timing, depth_m, sigma_m));
  }

 private:
  FrameTiming timing_;
  double depth_m_;
  double sigma_m_;
};

// Dead-reckoning relative-pose factor between consecutive keyframes a and b (SPEC §4, eq.
// 4.1): the measured increment (dx, dy, dθ) over dt seconds, corrected by the speed scale and
// the yaw-rate bias, against the increment of the two pose variables. The translation error is
// whitened along and across the direction of travel.
struct DeadReckoningIncrement {
  double dx_m = 0, dy_m = 0, dtheta_rad = 0, dt_s = 0;
  double sigma_along_m = 0.01, sigma_across_m = 0.01, sigma_theta_rad = 0.001;
  // false: the heading residual is 0 (the gyro rotation factor constrains the heading).
  bool use_heading = true;
};

class DeadReckoningCost {
 public:
  explicit DeadReckoningCost(const DeadReckoningIncrement& m) : m_(m) {
    heading_ = std::hypot(m.dx_m, m.dy_m) > 1e-9 ? std::atan2(m.dy_m, m.dx_m) : 0.0;
  }

  template <typename T>
  bool operator()(const T* pa, const T* pb, const T* motion, T* residual) const {
    T dx, dy, dth;
    RelativePose(pa[0], pa[1], pa[2], pb[0], pb[1], pb[2], &dx, &dy, &dth);
    // Model: a yaw-rate bias b turns the whole increment by -b dt (first order: the chord
    // by half of it); a speed scale stretches it.
    const T dth_true = m_.dtheta_rad - motion[1] * m_.dt_s;
    const T chord = -0.5 * motion[1] * m_.dt_s;
    const T c = cos(chord), s = sin(chord);
    const T mx = motion[0] * (c * m_.dx_m - s * m_.dy_m);
    const T my = motion[0] * (s * m_.dx_m + c * m_.dy_m);
    const double ch = std::cos(heading_), sh = std::sin(heading_);
    const T ex = dx - mx, ey = dy - my;
    residual[0] = (ch * ex + sh * ey) / m_.sigma_along_m;
    residual[1] = (-sh * ex + ch * ey) / m_.sigma_across_m;
    residual[2] = m_.use_heading ? (dth - dth_true) / m_.sigma_theta_rad : T(0.0);
    return true;
  }

  static ceres::CostFunction* Create(const DeadReckoningIncrement& m) {
    return new ceres::AutoDiffCostFunction<DeadReckoningCost, 3, 3, 3, 2>(new DeadReckoningCost(m));
  }

 private:
  DeadReckoningIncrement m_;
  double heading_ = 0.0;
};

// Body-tilt factor between consecutive keyframes a and b: the roll and pitch change against
// the integrated gyro roll and pitch rates (less their biases) with the first-order Euler
// coupling to the yaw turned in between (see FrameTiming), and the height change against the
// climb along the mean pitch over the forward distance dx. 3 residuals.
struct TiltIncrement {
  Eigen::Vector3d gyro_integral_rad = Eigen::Vector3d::Zero();  // ∫ω dt over [t_a, t_b]
  double dx_m = 0.0;                                            // forward distance, frame a
  double dt_s = 0.0;
  double sigma_tilt_rad = 0.001;
  double sigma_height_m = 0.02;
  // false: the roll and pitch residuals are 0 (the gyro rotation factor constrains them).
  bool use_tilt = true;
  // false: the height residual is 0 (the accelerometer factor constrains the height, and a
  // body pitching on its suspension does not climb).
  bool use_height = true;
};

class TiltIncrementCost {
 public:
  explicit TiltIncrementCost(const TiltIncrement& m) : m_(m) {}

  template <typename T>
  bool operator()(const T* ta, const T* tb, const T* bias, T* residual) const {
    const T roll_mean = 0.5 * (ta[1] + tb[1]), pitch_mean = 0.5 * (ta[2] + tb[2]);
    const T droll =
        m_.gyro_integral_rad.x() - bias[0] * m_.dt_s + pitch_mean * m_.gyro_integral_rad.z();
    const T dpitch =
        m_.gyro_integral_rad.y() - bias[1] * m_.dt_s - roll_mean * m_.gyro_integral_rad.z();
    residual[0] = m_.use_tilt ? (tb[1] - ta[1] - droll) / m_.sigma_tilt_rad : T(0.0);
    residual[1] = m_.use_tilt ? (tb[2] - ta[2] - dpitch) / m_.sigma_tilt_rad : T(0.0);
    residual[2] =
        m_.use_height ? (tb[0] - ta[0] + pitch_mean * m_.dx_m) / m_.sigma_height_m : T(0.0);
    return true;
  }

  static ceres::CostFunction* Create(const TiltIncrement& m) {
    return new ceres::AutoDiffCostFunction<TiltIncrementCost, 3, 3, 3, 2>(new TiltIncrementCost(m));
  }

 private:
  TiltIncrement m_;
};

// The body attitude world_from_body = Rz(θ) Ry(pitch) Rx(roll) (ZYX, as the simulator and
// ROS) of a keyframe pose (x, y, θ) and tilt (z, roll, pitch).
template <typename T>
Eigen::Matrix<T, 3, 3> BodyAttitude(const T* pose, const T* tilt) {
  using std::cos;
  using std::sin;
  const T c_yaw = cos(pose[2]), s_yaw = sin(pose[2]);
  const T c_pitch = cos(tilt[2]), s_pitch = sin(tilt[2]);
  const T c_roll = cos(tilt[1]), s_roll = sin(tilt[1]);
  Eigen::Matrix<T, 3, 3> r;
  r << c_yaw * c_pitch, c_yaw * s_pitch * s_roll - s_yaw * c_roll,
      c_yaw * s_pitch * c_roll + s_yaw * s_roll,  //
      s_yaw * c_pitch, s_yaw * s_pitch * s_roll + c_yaw * c_roll,
      s_yaw * s_pitch * c_roll - c_yaw * s_roll,  //
      -s_pitch, c_pitch * s_roll, c_pitch * c_roll;
  return r;
}

// Gyro rotation factor between consecutive keyframes a and b: the attitude change R_aᵀ R_b
// against the gyro's integrated rotation ΔR (DeadReckoningTable::GyroRotation) with the rate
// biases b = (roll, pitch, yaw) removed, r = Log((E ΔR E)ᵀ R_aᵀ R_b) / σ with E = Exp(-b dt/2)
// (the rotation part of IMU preintegration: Forster et al., "On-Manifold Preintegration for
// Real-Time Visual-Inertial Odometry", IEEE T-RO 2017, eq. 26). The symmetric split stands in
// for the bias Jacobian: by the symmetric BCH formula E Exp(θ) E = Exp(θ - b dt) up to
// |b| dt |θ|² / 6 (2e-5 rad at 0.01 rad/s, 0.5 s and a 0.15 rad turn), where a one-sided
// ΔR Exp(-b dt) errs by |b| dt |θ| / 2 (4e-4 rad). Exact ZYX kinematics, so the heading change
// of a tilted body turning and the roll/pitch coupling need no small-angle model. 3 residuals.
struct GyroRotationIncrement {
  Eigen::Quaterniond a_from_b = Eigen::Quaterniond::Identity();  // measured ΔR = R_a_from_b
  double dt_s = 0.0;
  double sigma_rad = 1e-4;
};

class GyroRotationCost {
 public:
  explicit GyroRotationCost(const GyroRotationIncrement& m)
      : m_(m), delta_(m.a_from_b.toRotationMatrix()) {}

  // pose (x, y, θ), tilt (z, roll, pitch); tilt_bias (roll, pitch rate), motion (scale, yaw
  // rate bias).
  template <typename T>
  bool operator()(const T* pa, const T* pb, const T* ta, const T* tb, const T* tilt_bias,
                  const T* motion, T* residual) const {
    const Eigen::Matrix<T, 3, 3> rel = BodyAttitude(pa, ta).transpose() * BodyAttitude(pb, tb);
    const double h = 0.5 * m_.dt_s;
    const T neg_half_bias_dt[3] = {-tilt_bias[0] * h, -tilt_bias[1] * h, -motion[1] * h};
    Eigen::Matrix<T, 3, 3> e;
    ceres::AngleAxisToRotationMatrix(neg_half_bias_dt, ceres::ColumnMajorAdapter3x3(e.data()));
    const Eigen::Matrix<T, 3, 3> measured = e * delta_.cast<T>() * e;
    const Eigen::Matrix<T, 3, 3> error = measured.transpose() * rel;
    T aa[3];
    ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(error.data()), aa);
    for (int i = 0; i < 3; ++i) residual[i] = aa[i] / m_.sigma_rad;
    return true;
  }

  static ceres::CostFunction* Create(const GyroRotationIncrement& m) {
    return new ceres::AutoDiffCostFunction<GyroRotationCost, 3, 3, 3, 3, 3, 2, 2>(
        new GyroRotationCost(m));
  }

 private:
  GyroRotationIncrement m_;
  Eigen::Matrix3d delta_;
};

// Prior on robot_from_cam from the rig file's sigmas: rotation error as the angle-axis of
// q * q_prior^-1 (the left tangent of EigenQuaternionManifold, robot axes), position error in
// the robot frame. 6 residuals.
class RigPriorCost {
 public:
  RigPriorCost(const Eigen::Quaterniond& robot_from_cam_q, const Eigen::Vector3d& cam_position,
               double sigma_rotation_rad, double sigma_translation_m)
      : q_(robot_from_cam_q.normalized()),
        p_(cam_position),
        sigma_r_(sigma_rotation_rad),
        sigma_t_(sigma_translation_m) {}

  template <typename T>
  bool operator()(const T* rig, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(rig);
    const Eigen::Quaternion<T> e = q * q_.conjugate().cast<T>();
    const T wxyz[4] = {e.w(), e.x(), e.y(), e.z()};
    T aa[3];
    ceres::QuaternionToAngleAxis(wxyz, aa);
    for (int i = 0; i < 3; ++i) {
      residual[i] = aa[i] / sigma_r_;
      residual[3 + i] = (rig[4 + i] - p_[i]) / sigma_t_;
    }
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Quaterniond& q, const Eigen::Vector3d& p,
                                     double sigma_rotation_rad, double sigma_translation_m) {
    return new ceres::AutoDiffCostFunction<RigPriorCost, 6, 7>(
        new RigPriorCost(q, p, sigma_rotation_rad, sigma_translation_m));
  }

 private:
  Eigen::Quaterniond q_;
  Eigen::Vector3d p_;
  double sigma_r_, sigma_t_;
};

// Gaussian prior on an N-vector block: (x - mean) / sigma, element-wise.
template <int N>
class VectorPriorCost {
 public:
  VectorPriorCost(const Eigen::Matrix<double, N, 1>& mean, const Eigen::Matrix<double, N, 1>& sigma)
      : mean_(mean), sigma_(sigma) {}
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    for (int i = 0; i < N; ++i) residual[i] = (x[i] - mean_[i]) / sigma_[i];
    return true;
  }
  static ceres::CostFunction* Create(const Eigen::Matrix<double, N, 1>& mean,
                                     const Eigen::Matrix<double, N, 1>& sigma) {
    return new ceres::AutoDiffCostFunction<VectorPriorCost<N>, N, N>(
        new VectorPriorCost<N>(mean, sigma));
  }

 private:
  Eigen::Matrix<double, N, 1> mean_, sigma_;
};

// Ground-plane factor (optional): the plane fitted to a keyframe's depth, n·x_cam + d = 0 with
// |n| = 1 and d > 0 (the camera's distance to the ground), against the ground of the planar
// model, z_robot = -path_height_m: n_pred = R_cam_from_robot e_z, d_pred = p_z + path_height_m.
// It makes the camera's height and tilt above the ground observable. 3 residuals (two tilt
// components of n in the optical frame, and d).
class GroundPlaneCost {
 public:
  GroundPlaneCost(const Eigen::Vector3d& normal_cam, double distance_m, double path_height_m,
                  double sigma_normal, double sigma_distance_m)
      : n_(normal_cam.normalized()),
        d_(distance_m),
        h_(path_height_m),
        sigma_n_(sigma_normal),
        sigma_d_(sigma_distance_m) {}

  template <typename T>
  bool operator()(const T* rig, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(rig);
    const Eigen::Matrix<T, 3, 1> n_pred = q.conjugate() * Eigen::Matrix<T, 3, 1>(T(0), T(0), T(1));
    residual[0] = (n_pred.x() - n_.x()) / sigma_n_;
    residual[1] = (n_pred.z() - n_.z()) / sigma_n_;
    residual[2] = (rig[6] + h_ - d_) / sigma_d_;
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& normal_cam, double distance_m,
                                     double path_height_m, double sigma_normal,
                                     double sigma_distance_m) {
    return new ceres::AutoDiffCostFunction<GroundPlaneCost, 3, 7>(
        new GroundPlaneCost(normal_cam, distance_m, path_height_m, sigma_normal, sigma_distance_m));
  }

 private:
  Eigen::Vector3d n_;
  double d_, h_, sigma_n_, sigma_d_;
};

// The manifold of the rig block.
ceres::Manifold* NewRigManifold();

// Standard deviations of the rig block from its 6x6 tangent-space covariance (row-major):
// rotation about the robot axes (rad), then the camera position (m). EigenQuaternionManifold's
// tangent is half the rotation vector (Plus: q = [cos|d|, sin|d| d/|d|] * x turns by 2|d|), so
// the rotation sigmas are twice the tangent's.
std::array<double, 6> RigSigmasFromTangentCovariance(const double* covariance_6x6);

}  // namespace roughlabel::calibration
