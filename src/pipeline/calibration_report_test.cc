// The calibration report's formats share one verdict per parameter.
#include "roughlabel/pipeline/calibration_report.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

namespace roughlabel::pipeline {
namespace {

CalibrateSessionSummary SummaryWithThreeVerdicts() {
  CalibrateSessionSummary s;
  s.bag_path = "s.bag";
  auto& params = s.result.parameters;
  params.push_back({"rotation_roll_rad", 0.01, 0.03, 0.001, true});
  params.push_back({"camera_z_m", 1.5, 0.05, 0.04, false});
  params.push_back({"time_offset_s", 0.03, 0.05, std::numeric_limits<double>::quiet_NaN(), false});
  s.front_end.speed_noise.samples = 0;
  return s;
}

TEST(CalibrationReportTest, ParameterVerdict) {
  const auto s = SummaryWithThreeVerdicts();
  EXPECT_EQ(ParameterVerdict(s.result.parameters[0]), "data");
  EXPECT_EQ(ParameterVerdict(s.result.parameters[1]), "prior");
  EXPECT_EQ(ParameterVerdict(s.result.parameters[2]), "unknown");
}

TEST(CalibrationReportTest, TextJsonAndYamlGiveTheSameVerdicts) {
  const auto s = SummaryWithThreeVerdicts();
  const std::string yaml = CalibrationExtraYaml(s);
  EXPECT_NE(yaml.find("observability:\n  rotation_roll_rad: data\n  camera_z_m: prior\n"
                      "  time_offset_s: unknown\n"),
            std::string::npos)
      << yaml;
  EXPECT_NE(yaml.find("  time_offset_s: .nan\n"), std::string::npos);
  const auto json = nlohmann::json::parse(CalibrationReportJson(s));
  ASSERT_EQ(json["parameters"].size(), 3u);
  EXPECT_EQ(json["parameters"][0]["verdict"], "data");
  EXPECT_EQ(json["parameters"][1]["verdict"], "prior");
  EXPECT_EQ(json["parameters"][2]["verdict"], "unknown");
  EXPECT_TRUE(json["parameters"][2]["sigma"].is_null());
  EXPECT_TRUE(json["odometry_speed_noise"]["sigma_mps"].is_null());
  const std::string text = FormatCalibrationReport(s);
  EXPECT_NE(text.find("not measurable (too few moving samples)"), std::string::npos);
  for (const char* verdict : {" data\n", " prior\n", " unknown\n"}) {
    EXPECT_NE(text.find(verdict), std::string::npos) << verdict << " in\n" << text;
  }
}

TEST(CalibrationReportTest, KeyframeStatesCsvHasARowPerKeyframe) {
  calibration::CalibrationResult r;
  r.keyframe_poses = {{1.0, 2.0, 3.0, 0.5}, {2.0, 3.0, 4.0, 0.25}};
  r.keyframe_tilts = {Eigen::Vector3d(0.1, 0.2, 0.3)};  // the second row: zero tilt
  EXPECT_EQ(KeyframeStatesCsv(r),
            "t_s,x_m,y_m,theta_rad,z_m,roll_rad,pitch_rad\n"
            "1,2,3,0.5,0.10000000000000001,0.20000000000000001,0.29999999999999999\n"
            "2,3,4,0.25,0,0,0\n");
}

// A converged solve with finite sigmas whose camera moved `rotation_deg` about robot z and
// `moved_m` along robot x from a nominal rig with prior sigmas 0.03 rad and 0.05 m.
CalibrateSessionSummary Solved(double rotation_deg, double moved_m) {
  CalibrateSessionSummary s;
  s.initial_rig.cam_from_robot.linear() = RobotFromOpticalRotation().transpose();
  Eigen::Isometry3d robot_from_cam = s.initial_rig.cam_from_robot.inverse();
  robot_from_cam.linear() =
      Eigen::AngleAxisd(rotation_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()) *
      robot_from_cam.linear();
  robot_from_cam.translation().x() += moved_m;
  s.result.cam_from_robot = robot_from_cam.inverse();
  s.result.converged = true;
  s.result.covariance_ok = true;
  s.result.termination = "CONVERGENCE: Function tolerance reached.";
  s.result.final_reprojection_rms_px = 0.4;
  s.result.parameters.push_back({"time_offset_s", 0.03, 0.05, 0.001, true});
  return s;
}

TEST(CalibrationReportTest, CalibrationVerdictRules) {
  const CalibrationVerdictOptions o;  // 5 prior sigmas: 0.15 rad = 8.594 deg, 0.25 m; 3 px
  EXPECT_EQ(CalibrationVerdict(Solved(2.0, 0.1), o), "usable");
  EXPECT_EQ(CalibrationVerdict(Solved(8.5, 0.24), o), "usable");
  auto s = Solved(2.0, 0.1);
  s.result.converged = false;
  s.result.termination = "NO_CONVERGENCE: Maximum number of iterations reached.";
  EXPECT_EQ(CalibrationVerdict(s, o).rfind("failed: the solve did not converge (NO_CONVERGENCE", 0),
            0u);
  s = Solved(2.0, 0.1);
  s.result.parameters[0].posterior_sigma = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(CalibrationVerdict(s, o).rfind(
                "failed: the standard deviation of time_offset_s is not finite", 0),
            0u);
  s = Solved(2.0, 0.1);
  s.result.covariance_ok = false;
  s.result.covariance_message = "rank deficient";
  EXPECT_EQ(CalibrationVerdict(s, o).rfind("failed: no standard deviations (rank deficient)", 0),
            0u);
  s = Solved(2.0, 0.1);
  s.result.time_offset_s = std::numeric_limits<double>::infinity();
  EXPECT_EQ(CalibrationVerdict(s, o).rfind("failed: a solved value is not finite", 0), 0u);
  // 25 deg off: "moved 25 deg ... more than 5 prior sigmas (8.594 deg)".
  EXPECT_EQ(CalibrationVerdict(Solved(25.0, 0.1), o)
                .rfind("failed: the camera rotation moved 25 deg from the nominal rig, more than "
                       "5 prior sigmas (8.594 deg)",
                       0),
            0u);
  EXPECT_EQ(CalibrationVerdict(Solved(2.0, 0.3), o)
                .rfind("failed: the camera position moved 0.3 m from the nominal rig", 0),
            0u);
  s = Solved(2.0, 0.1);
  s.result.final_reprojection_rms_px = 3.5;
  EXPECT_EQ(
      CalibrationVerdict(s, o).rfind("failed: the reprojection RMS after the solve is 3.5 px", 0),
      0u);
  CalibrationVerdictOptions bad;
  bad.max_reprojection_rms_px = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(bad.Check().ok());
}

TEST(CalibrationReportTest, TheVerdictIsInTheYamlTextAndJson) {
  auto s = Solved(2.0, 0.1);
  s.verdict = "failed: \"quoted\" reason";
  EXPECT_NE(CalibrationExtraYaml(s).find("  verdict: \"failed: 'quoted' reason\"\n"),
            std::string::npos);
  EXPECT_NE(FormatCalibrationReport(s).find("  verdict        failed: \"quoted\" reason\n"),
            std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(CalibrationReportJson(s))["verdict"], s.verdict);
}

}  // namespace
}  // namespace roughlabel::pipeline
