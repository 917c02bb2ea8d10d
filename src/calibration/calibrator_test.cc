// The joint solve on synthetic problems with a known answer (SPEC §8).
#include "roughlabel/calibration/calibrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "roughlabel/calibration/synthetic.h"

namespace roughlabel::calibration {
namespace {

double RotationErrorRad(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.rotation() * b.rotation().transpose()).angle();
}
double RotationErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return RotationErrorRad(a, b) * 180 / M_PI;
}
Eigen::Vector3d CameraPosition(const Eigen::Isometry3d& cam_from_robot) {
  return cam_from_robot.inverse().translation();
}
// The camera position error in the robot frame (m).
Eigen::Vector3d CameraPositionError(const Eigen::Isometry3d& cam_from_robot,
                                    const Eigen::Isometry3d& truth) {
  return CameraPosition(cam_from_robot) - CameraPosition(truth);
}
const ParameterEstimate& Param(const CalibrationResult& r, const std::string& name) {
  for (const auto& p : r.parameters)
    if (p.name == name) return p;
  ADD_FAILURE() << "no parameter " << name;
  return r.parameters.front();
}

// With noise-free data the priors only bias the answer by about (posterior sigma / prior
// sigma)² times the prior's error; very wide priors make that negligible (the unobservable
// height is not perturbed here), so the truth must be recovered to 1e-6.
CalibrationOptions NoiseFreeOptions() {
  CalibrationOptions o;
  o.loss = RobustLoss::kNone;
  o.outlier_threshold_px = 0;
  o.compute_covariance = false;
  o.ceres.function_tolerance = 1e-12;
  o.ceres.max_num_iterations = 40;
  o.speed_scale_sigma = 1e3;
  o.gyro_bias_sigma_radps = 1e3;
  o.reanchor_threshold_s = 0.0;  // one pass: the synthetic truth is exact from any offset
  // The synthetic body pitches on flat ground, which the within-interval climb model does not
  // know; the accelerometer would pin that mismatch on the rig from a 30 ms initial offset
  // (AccelerometerFactorKeepsTheNoiseFreeTruthOnceReanchored).
  o.accelerometer_factor = false;
  return o;
}
void WidenPriors(SyntheticSession* s) { s->problem.initial_rig.sigmas = {1e3, 1e3, 1e3}; }

TEST(CalibratorTest, NoiseFreeProblemRecoversTheTruthTo1e6) {
  SyntheticOptions so;
  so.duration_s = 6.0;
  so.num_landmarks = 250;
  so.time_offset_s = 0.037;
  SyntheticSession s = MakeSyntheticSession(so);
  WidenPriors(&s);
  CalibrationOptions o = NoiseFreeOptions();
  const auto r = Calibrate(s.problem, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_LT(RotationErrorRad(r->cam_from_robot, s.truth.cam_from_robot), 1e-6);
  EXPECT_LT(CameraPositionError(r->cam_from_robot, s.truth.cam_from_robot).norm(), 1e-6);
  EXPECT_NEAR(r->time_offset_s, so.time_offset_s, 1e-6);
  EXPECT_NEAR(r->speed_scale, 1.0, 1e-6);
  EXPECT_NEAR(r->gyro_bias_radps, 0.0, 1e-6);
  EXPECT_LT(r->final_reprojection_rms_px, 1e-4);
  EXPECT_GT(r->initial_reprojection_rms_px, 5.0);
  // Keyframe poses: at IMU time stamp + initial offset, the true pose there.
  ASSERT_EQ(r->keyframe_poses.size(), s.truth_poses_at_keyframes.size());
  const DeadReckoningTable truth(s.true_motion);
  for (const PathSample& p : r->keyframe_poses) {
    const PathSample t = truth.PoseAt(p.t_s);
    EXPECT_NEAR(p.x_m, t.x_m, 1e-6);
    EXPECT_NEAR(p.y_m, t.y_m, 1e-6);
    EXPECT_NEAR(p.theta_rad, t.theta_rad, 1e-6);
  }
}

TEST(CalibratorTest, NoiseFreeRecoversSpeedScaleAndGyroBias) {
  SyntheticOptions so;
  so.duration_s = 6.0;
  so.num_landmarks = 250;
  so.speed_scale = 1.03;
  so.gyro_bias_radps = 0.002;
  SyntheticSession s = MakeSyntheticSession(so);
  WidenPriors(&s);
  CalibrationOptions o = NoiseFreeOptions();
  const auto r = Calibrate(s.problem, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_NEAR(r->speed_scale, 1.03, 1e-5);
  EXPECT_NEAR(r->gyro_bias_radps, 0.002, 1e-5);
  EXPECT_NEAR(r->time_offset_s, so.time_offset_s, 1e-5);
  EXPECT_LT(RotationErrorRad(r->cam_from_robot, s.truth.cam_from_robot), 1e-5);
}

// A body that rolls and pitches (1.5°, suspension-like): the tilt model recovers the rig and
// the offset; the planar model (body_tilt off) folds the tilt into them. Noise-free, so the
// remaining error is the model's: the gyro's yaw rate is the body z rate, not dψ/dt.
TEST(CalibratorTest, BodyRollAndPitchAreModelledNotFoldedIntoTheOffset) {
  SyntheticOptions so;
  so.duration_s = 8.0;
  so.num_landmarks = 300;
  so.body_tilt_amplitude_rad = 0.026;
  SyntheticSession s = MakeSyntheticSession(so);
  WidenPriors(&s);
  CalibrationOptions o = NoiseFreeOptions();
  const auto r = Calibrate(s.problem, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  const double rot_deg = RotationErrorDeg(r->cam_from_robot, s.truth.cam_from_robot);
  const double off_ms = 1e3 * std::abs(r->time_offset_s - so.time_offset_s);
  EXPECT_LT(rot_deg, 0.01);
  EXPECT_LT(off_ms, 0.1);
  EXPECT_LT(r->final_reprojection_rms_px, 0.05);
  // The recovered body tilt follows the truth's 1.5° oscillation.
  ASSERT_EQ(r->keyframe_tilts.size(), s.truth_tilt_at_keyframes.size());
  double max_tilt_error = 0.0;
  for (size_t k = 0; k < r->keyframe_tilts.size(); ++k) {
    const Eigen::Vector2d e = r->keyframe_tilts[k].tail<2>() - s.truth_tilt_at_keyframes[k];
    max_tilt_error = std::max(max_tilt_error, e.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(max_tilt_error, 0.1 * M_PI / 180);

  o.estimate_body_tilt = false;
  const auto planar = Calibrate(s.problem, o);
  ASSERT_TRUE(planar.ok()) << planar.status().message();
  const double planar_rot_deg = RotationErrorDeg(planar->cam_from_robot, s.truth.cam_from_robot);
  const double planar_off_ms = 1e3 * std::abs(planar->time_offset_s - so.time_offset_s);
  std::cout << "body tilt model: rotation error " << rot_deg << " deg, offset error " << off_ms
            << " ms, reprojection RMS " << r->final_reprojection_rms_px
            << " px; planar model: " << planar_rot_deg << " deg, " << planar_off_ms << " ms, "
            << planar->final_reprojection_rms_px << " px\n";
  EXPECT_GT(planar->final_reprojection_rms_px, 10 * r->final_reprojection_rms_px);
  EXPECT_GT(planar_rot_deg + planar_off_ms, 10 * (rot_deg + off_ms));
}

TEST(CalibratorTest, ABodyLeanIsNotFoldedIntoTheCameraRoll) {
  // A vehicle leaning 0.57° to one side (a load) while it turns: yaw about the leaning body's
  // z couples into pitch (GyroRotationCost's exact kinematics, or TiltIncrementCost's first
  // order), which is what separates the lean from the camera's roll. (A constant pitch lean would
  // contradict the climb model: the robot frame's x axis is along the ground, SPEC §2.)
  SyntheticOptions so;
  so.duration_s = 8.0;
  so.num_landmarks = 300;
  so.body_tilt_amplitude_rad = 0.01;
  so.body_lean_roll_rad = 0.01;
  SyntheticSession s = MakeSyntheticSession(so);
  WidenPriors(&s);
  CalibrationOptions o = NoiseFreeOptions();
  const auto r = Calibrate(s.problem, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  const double rot_deg = RotationErrorDeg(r->cam_from_robot, s.truth.cam_from_robot);
  EXPECT_LT(rot_deg, 0.01);
  // Holding every keyframe level instead folds the lean into the camera's roll.
  o.tilt_prior_sigma_rad = 1e-5;
  const auto level = Calibrate(s.problem, o);
  ASSERT_TRUE(level.ok()) << level.status().message();
  const double level_deg = RotationErrorDeg(level->cam_from_robot, s.truth.cam_from_robot);
  std::cout << "lean 0.57 deg: rotation error " << rot_deg << " deg; held level: " << level_deg
            << " deg\n";
  EXPECT_GT(level_deg, 0.3);
}

TEST(CalibratorTest, AccelerometerFactorKeepsTheNoiseFreeTruthOnceReanchored) {
  // The synthetic specific force is exact; the dead-reckoned truth it is compared with is the
  // trapezoid integral of the speed at 200 Hz (at the truth the factor's residuals are below
  // 0.003 sigma). A frame's pose is carried from its keyframe variable's time (stamp + the
  // initial offset, here 10 ms early) to its own by a climb along the pitch, which the
  // synthetic body, pitching on flat ground, does not do; the accelerometer pins the heights,
  // so one pass puts that into the rig, and the re-anchored second pass removes it.
  SyntheticOptions so;
  so.duration_s = 8.0;
  so.num_landmarks = 300;
  so.body_tilt_amplitude_rad = 0.026;
  so.speed_scale = 1.03;
  so.initial_time_offset_s = 0.020;
  SyntheticSession s = MakeSyntheticSession(so);
  WidenPriors(&s);
  CalibrationOptions o = NoiseFreeOptions();
  o.accelerometer_factor = true;
  const auto one_pass = Calibrate(s.problem, o);
  o.reanchor_threshold_s = 0.0005;
  const auto r = Calibrate(s.problem, o);
  ASSERT_TRUE(r.ok() && one_pass.ok());
  const auto position_error = [&](const CalibrationResult& x) {
    return CameraPositionError(x.cam_from_robot, s.truth.cam_from_robot).norm();
  };
  std::cout << "camera position error: one pass " << position_error(*one_pass) << " m, re-anchored "
            << position_error(*r) << " m\n";
  EXPECT_FALSE(one_pass->reanchored);
  EXPECT_GT(position_error(*one_pass), 3e-3);
  EXPECT_TRUE(r->reanchored);
  EXPECT_NEAR(r->first_pass_time_offset_s, one_pass->time_offset_s, 1e-9);
  EXPECT_LT(RotationErrorDeg(r->cam_from_robot, s.truth.cam_from_robot), 0.005);
  EXPECT_LT(position_error(*r), 1e-3);
  EXPECT_NEAR(r->time_offset_s, so.time_offset_s, 1e-4);
  EXPECT_NEAR(r->speed_scale, 1.03, 1e-4);
  EXPECT_LT(r->accel_bias_mps2.norm(), 1e-3);
  ASSERT_EQ(r->keyframe_velocities_mps.size(), s.truth_poses_at_keyframes.size());
  EXPECT_LT(r->final_reprojection_rms_px, 0.01);
  // Without the body-tilt model there is no attitude for the accelerometer: a clear error.
  o.estimate_body_tilt = false;
  EXPECT_FALSE(Calibrate(s.problem, o).ok());
}

// The true IMU velocity of a synthetic session at IMU time t: the speed (linear between the
// samples) along the dead-reckoned heading; the synthetic drive is planar.
Eigen::Vector3d TruthVelocity(const SyntheticSession& s, double t) {
  const DeadReckoningTable truth(s.true_motion);
  const int i = truth.IntervalIndex(t);
  const double a = (t - truth.IntervalStart(i)) / (truth.IntervalEnd(i) - truth.IntervalStart(i));
  const double v = (1 - a) * s.true_motion[i].speed_mps + a * s.true_motion[i + 1].speed_mps;
  const double theta = truth.PoseAt(t).theta_rad;
  return Eigen::Vector3d(v * std::cos(theta), v * std::sin(theta), 0.0);
}

TEST(CalibratorTest, ReanchoringBackInTimeKeepsTheTruthAndTheVelocities) {
  // The coarse offset 10 ms late: the second pass's variables move back in time, and its
  // warm start carries velocities and heights backwards through the preintegration.
  SyntheticOptions so;
  so.duration_s = 6.0;
  so.num_landmarks = 250;
  so.body_tilt_amplitude_rad = 0.026;
  so.initial_time_offset_s = 0.040;
  SyntheticSession s = MakeSyntheticSession(so);
  WidenPriors(&s);
  CalibrationOptions o = NoiseFreeOptions();
  o.accelerometer_factor = true;
  o.reanchor_threshold_s = 0.0005;
  const auto r = Calibrate(s.problem, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_TRUE(r->reanchored);
  EXPECT_LT(CameraPositionError(r->cam_from_robot, s.truth.cam_from_robot).norm(), 1e-3);
  EXPECT_NEAR(r->time_offset_s, so.time_offset_s, 1e-4);
  ASSERT_EQ(r->keyframe_velocities_mps.size(), r->keyframe_poses.size());
  double worst = 0.0;
  for (size_t k = 0; k < r->keyframe_poses.size(); ++k) {
    const Eigen::Vector3d e =
        r->keyframe_velocities_mps[k] - TruthVelocity(s, r->keyframe_poses[k].t_s);
    worst = std::max(worst, e.norm());
  }
  EXPECT_LT(worst, 0.01);  // m/s, against 5 +- 2 m/s of speed
}

TEST(CalibratorTest, AnImuWithoutAccelerationIsAnErrorWithTheFlagToUse) {
  SyntheticOptions so;
  so.duration_s = 4.0;
  so.num_landmarks = 100;
  SyntheticSession s = MakeSyntheticSession(so);
  for (MotionSample& m : s.problem.motion) m.specific_force_mps2.setZero();
  const auto r = Calibrate(s.problem, CalibrationOptions());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("--calib_accelerometer=false"), std::string::npos)
      << r.status().message();
}

TEST(CalibratorTest, AccelerometerFactorTightensTheCameraLateralOffset) {
  // With noisy pixels and only the dead reckoning's slow 0.01 m/s term the camera's lateral
  // offset y is seen through the forward speed in turns; the accelerometer adds the camera's
  // acceleration (ω̇ × r, ω² r) and tightens it.
  SyntheticOptions so;
  so.duration_s = 8.0;
  so.num_landmarks = 300;
  so.body_tilt_amplitude_rad = 0.026;
  so.pixel_noise_px = 0.5;
  so.initial_time_offset_s = 0.0295;  // as the coarse search would start it
  SyntheticSession s = MakeSyntheticSession(so);
  CalibrationOptions o;
  o.ceres.num_threads = 2;
  o.reanchor_threshold_s = 0.0;
  o.accelerometer_factor = false;
  const auto without = Calibrate(s.problem, o);
  o.accelerometer_factor = true;
  const auto with = Calibrate(s.problem, o);
  ASSERT_TRUE(without.ok() && with.ok());
  const double sigma_without = Param(*without, "camera_y_m").posterior_sigma;
  const double sigma_with = Param(*with, "camera_y_m").posterior_sigma;
  const double y_without = CameraPositionError(without->cam_from_robot, s.truth.cam_from_robot).y();
  const double y_with = CameraPositionError(with->cam_from_robot, s.truth.cam_from_robot).y();
  std::cout << "camera y sigma without the accelerometer " << sigma_without << " m, with it "
            << sigma_with << " m; errors " << y_without << " / " << y_with << " m\n";
  EXPECT_LT(sigma_with, 0.7 * sigma_without);
  EXPECT_LT(std::abs(y_with), 3.0 * sigma_with);
}

TEST(CalibratorTest, HeightIsPriorDeterminedWithoutGroundPlaneAndDataDeterminedWithIt) {
  SyntheticOptions so;
  so.duration_s = 8.0;
  so.num_landmarks = 300;
  so.pixel_noise_px = 0.5;
  so.depth_noise_per_m2 = 0.001;
  so.perturb_height = true;
  SyntheticSession s = MakeSyntheticSession(so);
  CalibrationOptions o;
  const auto r = Calibrate(s.problem, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_TRUE(r->covariance_ok) << r->covariance_message;
  EXPECT_FALSE(Param(*r, "camera_z_m").data_determined);
  EXPECT_NEAR(Param(*r, "camera_z_m").posterior_sigma, s.problem.initial_rig.sigmas.translation_m,
              0.1 * s.problem.initial_rig.sigmas.translation_m);
  EXPECT_TRUE(Param(*r, "time_offset_s").data_determined);
  EXPECT_TRUE(Param(*r, "rotation_yaw_rad").data_determined);
  EXPECT_TRUE(Param(*r, "rotation_pitch_rad").data_determined);
  EXPECT_NEAR(r->time_offset_s, so.time_offset_s, 1e-3);
  EXPECT_LT(RotationErrorRad(r->cam_from_robot, s.truth.cam_from_robot), 0.1 * M_PI / 180);
  const Eigen::Vector3d e = CameraPositionError(r->cam_from_robot, s.truth.cam_from_robot);
  // The lever arm in the plane is only weakly observable in 12 s (through the turns).
  EXPECT_LT(e.head<2>().norm(), 0.05);

  so.ground_planes = true;
  SyntheticSession g = MakeSyntheticSession(so);
  o.use_ground_plane = true;
  const auto rg = Calibrate(g.problem, o);
  ASSERT_TRUE(rg.ok()) << rg.status().message();
  EXPECT_TRUE(Param(*rg, "camera_z_m").data_determined);
  const Eigen::Vector3d eg = CameraPositionError(rg->cam_from_robot, g.truth.cam_from_robot);
  EXPECT_LT(std::abs(eg.z()), 0.01);
}

TEST(CalibratorTest, ConstantSpeedAndYawRateLeaveTheOffsetToThePrior) {
  SyntheticOptions so;
  so.duration_s = 6.0;
  so.num_landmarks = 250;
  so.constant_motion = true;
  so.pixel_noise_px = 0.5;
  SyntheticSession s = MakeSyntheticSession(so);
  CalibrationOptions o;
  o.estimate_gyro_bias = false;
  o.estimate_speed_scale = false;
  const auto r = Calibrate(s.problem, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_TRUE(r->covariance_ok) << r->covariance_message;
  EXPECT_FALSE(Param(*r, "time_offset_s").data_determined)
      << Param(*r, "time_offset_s").posterior_sigma;
}

TEST(CalibratorTest, TooFewKeyframesIsAnError) {
  SyntheticSession s = MakeSyntheticSession({});
  s.problem.keyframe_stamps_s.resize(2);
  const auto r = Calibrate(s.problem, {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("at least 3 keyframes"), std::string::npos);
}

TEST(CalibratorTest, KeyframeStampsOutOfOrderAreAnErrorNotACrash) {
  SyntheticSession s = MakeSyntheticSession({});
  s.problem.keyframe_stamps_s[5] = s.problem.keyframe_stamps_s[4];  // a duplicate stamp
  const auto r = Calibrate(s.problem, {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("keyframe stamps must increase: keyframe 5"),
            std::string::npos)
      << r.status().message();
}

TEST(CalibratorTest, NoTracksIsAnError) {
  SyntheticSession s = MakeSyntheticSession({});
  s.problem.tracks.clear();
  const auto r = Calibrate(s.problem, {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("no feature track"), std::string::npos);
}

TEST(CorrectedTrajectoryTest, PassesThroughKeyframesAndFollowsDeadReckoningBetween) {
  std::vector<MotionSample> motion;
  for (int i = 0; i <= 200; ++i) motion.push_back({i * 0.01, 2.0, 0.2});
  const DeadReckoningTable dr(motion);
  Path kf = {dr.PoseAt(0.5), dr.PoseAt(1.0), dr.PoseAt(1.5)};
  kf[1].x_m += 0.1;  // a corrected keyframe
  const Path out = CorrectedTrajectory(motion, kf, 1.0, 0.0);
  ASSERT_EQ(out.size(), motion.size());
  EXPECT_NEAR(out[100].x_m, kf[1].x_m, 1e-9);
  EXPECT_NEAR(out[50].x_m, kf[0].x_m, 1e-9);
  EXPECT_NEAR(out[10].x_m, dr.poses()[10].x_m, 1e-9);         // before the first keyframe
  EXPECT_NEAR(out[75].x_m, dr.poses()[75].x_m + 0.05, 1e-3);  // blended halfway
  EXPECT_NEAR(out[180].y_m, dr.poses()[180].y_m, 1e-9);       // after the last
}

}  // namespace
}  // namespace roughlabel::calibration
