// The calibration report's formats share one verdict per parameter.
#include "roughlabel/pipeline/calibration_report.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace roughlabel::pipeline
