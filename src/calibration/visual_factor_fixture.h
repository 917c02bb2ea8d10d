// A turning drive and one keyframe observing one landmark: the visual factors' test fixture
// (cost_functions_test.cc, frame_carry_test.cc).
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "roughlabel/calibration/prior_cost.h"
#include "roughlabel/calibration/propagation.h"
#include "roughlabel/calibration/synthetic.h"
#include "roughlabel/calibration/visual_cost.h"

namespace roughlabel::calibration {

// 2 s at 200 Hz: speed, yaw, roll and pitch rates all varying.
inline std::vector<MotionSample> TurningMotion() {
  std::vector<MotionSample> m;
  for (int i = 0; i <= 400; ++i) {
    const double t = i * 0.005;
    m.push_back({10.0 + t, 4.0 + std::sin(t), 0.3 * std::cos(2 * t), 0.2 * std::sin(7 * t),
                 -0.15 * std::cos(5 * t)});
  }
  return m;
}

struct VisualFactorFixture {
  DeadReckoningTable dr{TurningMotion()};
  std::array<double, 3> pose = {1.0, -2.0, 0.3};
  std::array<double, 7> rig;
  double offset = 0.031;
  std::array<double, 3> landmark;
  std::array<double, 2> motion = {1.02, 0.003};
  std::array<double, 3> tilt = {0.04, 0.02, -0.03};  // z, roll, pitch
  std::unique_ptr<ceres::Manifold> rig_manifold{NewRigManifold()};
  VisualFactorFixture() {
    const Eigen::Isometry3d rfc = SyntheticCamFromRobot().inverse();
    const Eigen::Quaterniond q(rfc.rotation());
    rig = {q.x(),
           q.y(),
           q.z(),
           q.w(),
           rfc.translation().x(),
           rfc.translation().y(),
           rfc.translation().z()};
    // A point 12 m ahead, 2 m left, on the ground.
    landmark = {pose[0] + 12 * std::cos(0.3) - 2 * std::sin(0.3),
                pose[1] + 12 * std::sin(0.3) + 2 * std::cos(0.3), -2.0};
  }
  // The frame is at IMU time 10.7425, mid-way between two IMU samples.
  FrameTiming Timing() const { return {&dr, 10.7115, 10.70}; }
};

}  // namespace roughlabel::calibration
