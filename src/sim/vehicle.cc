#include "roughlabel/sim/vehicle.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "roughlabel/core/options_check.h"

namespace roughlabel::sim {

Eigen::Matrix3d RotationFromEuler(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d VehicleTrajectory::WorldFromRobotAtStep(size_t k) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = RotationFromEuler(yaw_rad[k], pitch_rad[k], roll_rad[k]);
  T.translation() = Eigen::Vector3d(x_m[k], y_m[k], z_m[k]);
  return T;
}

Eigen::Isometry3d VehicleTrajectory::WorldFromRobot(double t_s) const {
  const double g = std::clamp(t_s / step_s, 0.0, static_cast<double>(size() - 1));
  const size_t k = std::min(static_cast<size_t>(g), size() - 2);
  const double f = g - k;
  auto lerp = [&](const std::vector<double>& v) { return v[k] + f * (v[k + 1] - v[k]); };
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = RotationFromEuler(lerp(yaw_rad), lerp(pitch_rad), lerp(roll_rad));
  T.translation() = Eigen::Vector3d(lerp(x_m), lerp(y_m), lerp(z_m));
  return T;
}

namespace {

struct State {
  double z = 0.0, vz = 0.0;          // heave of the robot origin
  double pitch = 0.0, vpitch = 0.0;  // about robot y (nose down positive)
  double roll = 0.0, vroll = 0.0;    // about robot x (left side up positive)
  std::array<double, 4> zw{}, vw{};  // wheel centre heights and rates
};

}  // namespace

VehicleTrajectory SimulateVehicle(const World& world, const DrivePlan& plan,
                                  const VehicleOptions& o) {
  VehicleTrajectory out;
  out.step_s = plan.step_s;
  const size_t n = plan.size();
  for (auto* v : {&out.x_m, &out.y_m, &out.z_m, &out.yaw_rad, &out.pitch_rad, &out.roll_rad,
                  &out.speed_mps, &out.yaw_rate_radps}) {
    v->resize(n);
  }
  out.wheel_ground_m.resize(4 * n);
  const double dt = plan.step_s;
  const double half_base = 0.5 * o.wheelbase_m, half_track = 0.5 * o.track_m;
  const std::array<double, 4> wx = {half_base, half_base, -half_base, -half_base};
  const std::array<double, 4> wy = {half_track, -half_track, half_track, -half_track};
  const double m_corner = o.sprung_mass_kg / 4.0;
  const double g = o.gravity_mps2;
  const double tire_static = (m_corner + o.unsprung_mass_kg) * g / o.tire_npm;
  // Strut length (origin height minus wheel height) at rest on flat ground.
  const double strut_static = o.path_height_m - (o.wheel_radius_m - tire_static);
  const double spring_static = m_corner * g;

  // Ground under wheel i as a pneumatic tyre envelops it: the mean over a 3 x 3 pattern
  // covering the contact patch (+-contact_half_length_m along the heading, +-half that
  // across), which filters out grain much shorter than the patch.
  auto ground = [&](double x, double y, double yaw, int i) {
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double px = x + c * wx[i] - s * wy[i], py = y + s * wx[i] + c * wy[i];
    const double l = o.contact_half_length_m, w = 0.5 * o.contact_half_length_m;
    double sum = 0.0;
    for (int a = -1; a <= 1; ++a) {
      for (int b = -1; b <= 1; ++b) {
        sum += world.Height(px + c * a * l - s * b * w, py + s * a * l + c * b * w);
      }
    }
    return sum / 9.0;
  };

  // Initial state: static equilibrium on the ground under the wheels (least-squares plane).
  State st;
  std::array<double, 4> gr{};
  for (int i = 0; i < 4; ++i) gr[i] = ground(plan.x_m[0], plan.y_m[0], plan.yaw_rad[0], i);
  const double mean_g = (gr[0] + gr[1] + gr[2] + gr[3]) / 4.0;
  st.pitch = -((gr[0] + gr[1]) - (gr[2] + gr[3])) / (4.0 * half_base);
  st.roll = ((gr[0] + gr[2]) - (gr[1] + gr[3])) / (4.0 * half_track);
  st.z = mean_g + o.path_height_m;
  for (int i = 0; i < 4; ++i) st.zw[i] = gr[i] + o.wheel_radius_m - tire_static;

  const int preroll_steps = static_cast<int>(std::lround(o.preroll_s / dt));
  for (int k = -preroll_steps; k < static_cast<int>(n); ++k) {
    const size_t kp = static_cast<size_t>(std::max(k, 0));
    const double x = plan.x_m[kp], y = plan.y_m[kp], yaw = plan.yaw_rad[kp];
    const double v = k < 0 ? 0.0 : plan.speed_mps[kp];
    const double a_long = k < 0 ? 0.0 : plan.accel_mps2[kp];
    const double a_lat = k < 0 ? 0.0 : v * plan.yaw_rate_radps[kp];
    for (int i = 0; i < 4; ++i) gr[i] = ground(x, y, yaw, i);
    if (k >= 0) {
      out.x_m[kp] = x;
      out.y_m[kp] = y;
      out.yaw_rad[kp] = yaw;
      out.z_m[kp] = st.z;
      out.pitch_rad[kp] = st.pitch;
      out.roll_rad[kp] = st.roll;
      out.speed_mps[kp] = v;
      out.yaw_rate_radps[kp] = plan.yaw_rate_radps[kp];
      for (int i = 0; i < 4; ++i) out.wheel_ground_m[4 * kp + i] = static_cast<float>(gr[i]);
    }
    // Forces (small-angle body kinematics): strut i attaches at z - x_i pitch + y_i roll.
    double force_z = -o.sprung_mass_kg * g;
    double torque_pitch = -o.sprung_mass_kg * a_long * o.cg_height_m;  // squat / dive
    double torque_roll = o.sprung_mass_kg * a_lat * o.cg_height_m;     // roll out of the turn
    std::array<double, 4> wheel_accel{};
    for (int i = 0; i < 4; ++i) {
      const double attach = st.z - wx[i] * st.pitch + wy[i] * st.roll;
      const double attach_rate = st.vz - wx[i] * st.vpitch + wy[i] * st.vroll;
      const double stroke = attach - st.zw[i] - strut_static;  // > 0: extended
      const double stroke_rate = attach_rate - st.vw[i];
      double f = spring_static - o.spring_npm * stroke - o.damper_nspm * stroke_rate;
      if (std::abs(stroke) > o.travel_m) {  // bump stop / droop stop
        const double excess = stroke - std::copysign(o.travel_m, stroke);
        f -= o.bump_stop_factor * o.spring_npm * excess;
      }
      const double compression = gr[i] + o.wheel_radius_m - st.zw[i];
      const double f_tire = compression > 0.0
                                ? std::max(0.0, o.tire_npm * compression - o.tire_nspm * st.vw[i])
                                : 0.0;
      wheel_accel[i] = (f_tire - f) / o.unsprung_mass_kg - g;
      force_z += f;
      torque_pitch += -wx[i] * f;
      torque_roll += wy[i] * f;
    }
    // Semi-implicit Euler (velocities first): its positions' second difference equals the
    // accelerations, which the IMU model relies on.
    st.vz += dt * force_z / o.sprung_mass_kg;
    st.vpitch += dt * torque_pitch / o.pitch_inertia_kgm2;
    st.vroll += dt * torque_roll / o.roll_inertia_kgm2;
    st.z += dt * st.vz;
    st.pitch += dt * st.vpitch;
    st.roll += dt * st.vroll;
    for (int i = 0; i < 4; ++i) {
      st.vw[i] += dt * wheel_accel[i];
      st.zw[i] += dt * st.vw[i];
    }
  }
  return out;
}

Status VehicleOptions::Check() const {
  return AllPositive({{"wheelbase_m", wheelbase_m},
                      {"track_m", track_m},
                      {"path_height_m", path_height_m},
                      {"sprung_mass_kg", sprung_mass_kg},
                      {"unsprung_mass_kg", unsprung_mass_kg},
                      {"roll_inertia_kgm2", roll_inertia_kgm2},
                      {"pitch_inertia_kgm2", pitch_inertia_kgm2},
                      {"spring_npm", spring_npm},
                      {"damper_nspm", damper_nspm},
                      {"tire_npm", tire_npm},
                      {"wheel_radius_m", wheel_radius_m},
                      {"travel_m", travel_m},
                      {"gravity_mps2", gravity_mps2}});
}

}  // namespace roughlabel::sim
