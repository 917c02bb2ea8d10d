// End-to-end tests of issue 20's footprint truth and occlusion check: `simulate` writes
// truth/footprint and truth/range; `label` with and without --occlusion_check; `evaluate`
// reports footprint precision and recall per range bin, and the check does not lower the
// precision; --occlusion_check=false labels exactly as a check that removes nothing; with
// --write_label_time `evaluate` adds the felt precision (evaluation/felt_footprint.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "roughlabel/io/files.h"
#include "tests/test_util.h"

namespace roughlabel {
namespace {

using testing_util::MakeTempDir;
using testing_util::RunRoughlabel;

class Footprint : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(MakeTempDir("footprint_session"));
    const auto sim = RunRoughlabel(
        "simulate --duration_s 8 --camera_width 256 --camera_height 136 --camera_fx 150 "
        "--camera_fy 150 --truth_label_rows 75 --seed 2 --out " +
        *dir_ + "/sim");
    ASSERT_EQ(sim.exit_code, 0) << sim.stderr_text;
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Sim() { return *dir_ + "/sim"; }
  static testing_util::CommandResult Label(const std::string& out, const std::string& extra) {
    return RunRoughlabel("label --bag " + Sim() + "/session.bag --rig " + Sim() +
                         "/truth/rig.yaml --trajectory " + Sim() +
                         "/truth/trajectory.csv --start_width_px 181 --max_label_rows 75 "
                         "--progress=false --overlays=false --plots=false --threads 2 --out " +
                         *dir_ + "/" + out + " " + extra);
  }
  static nlohmann::json Json(const std::string& path) {
    return nlohmann::json::parse(io::ReadFile(path).value());
  }
  static nlohmann::json Evaluate(const std::string& label) {
    const std::string json = *dir_ + "/" + label + ".json";
    const auto r = RunRoughlabel("evaluate --allow_unpaired --gt " + Sim() + " --pred " + *dir_ +
                                 "/" + label + " --json " + json);
    EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
    EXPECT_NE(r.stdout_text.find("footprint (vehicle width 1.40 m"), std::string::npos)
        << r.stdout_text;
    return Json(json);
  }
  static std::string* dir_;
};
std::string* Footprint::dir_ = nullptr;

TEST_F(Footprint, SimulateWritesFootprintAndRangeTruthInTheLabelRows) {
  const cv::Mat distance = cv::imread(Sim() + "/truth/footprint/000030.tiff", cv::IMREAD_UNCHANGED);
  const cv::Mat range = cv::imread(Sim() + "/truth/range/000030.tiff", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(distance.type(), CV_32FC1);
  ASSERT_EQ(range.type(), CV_32FC1);
  ASSERT_EQ(distance.size(), cv::Size(256, 136));
  EXPECT_TRUE(std::isnan(distance.at<float>(136 - 76, 128)));  // above the 75 truth rows
  // The bottom row's centre sees the ground just ahead of the robot, on its own path.
  EXPECT_LT(distance.at<float>(135, 128), 0.7f);
  EXPECT_GT(range.at<float>(135, 128), 1.0f);
  EXPECT_LT(range.at<float>(135, 128), 5.0f);
}

TEST_F(Footprint, OcclusionCheckDoesNotLowerPrecision) {
  const auto off = Label("off", "--occlusion_check=false");
  ASSERT_EQ(off.exit_code, 0) << off.stderr_text;
  const auto on = Label("on", "");
  ASSERT_EQ(on.exit_code, 0) << on.stderr_text;
  const nlohmann::json m_off = Json(*dir_ + "/off/manifest.json");
  const nlohmann::json m_on = Json(*dir_ + "/on/manifest.json");
  EXPECT_FALSE(m_off["counts"]["occlusion"]["active"].get<bool>());
  EXPECT_TRUE(m_on["counts"]["occlusion"]["active"].get<bool>());
  EXPECT_GT(m_on["counts"]["occlusion"]["frames_checked"].get<int>(), 0);
  const int64_t removed = m_on["counts"]["occlusion"]["pixels_removed"].get<int64_t>();
  EXPECT_EQ(m_off["counts"]["occlusion"]["pixels_removed"].get<int64_t>(), 0);

  const nlohmann::json e_off = Evaluate("off");
  const nlohmann::json e_on = Evaluate("on");
  const auto& all_off = e_off["footprint"]["all"];
  const auto& all_on = e_on["footprint"]["all"];
  EXPECT_EQ(all_off["labeled"].get<int64_t>() - all_on["labeled"].get<int64_t>() +
                e_off["footprint"]["labeled_unscored"].get<int64_t>() -
                e_on["footprint"]["labeled_unscored"].get<int64_t>(),
            removed);
  EXPECT_GE(all_on["precision"].get<double>(), all_off["precision"].get<double>());
  EXPECT_GT(all_off["precision"].get<double>(), 0.5);  // the true rig lands on the path
  EXPECT_GT(all_off["recall"].get<double>(), 0.3);
  ASSERT_EQ(e_on["footprint"]["bins"].size(), 4u);
  EXPECT_EQ(e_on["footprint"]["bins"][0]["range"], "0-5");
}

TEST_F(Footprint, StrictToleranceRemovesPixelsAndCountsThem) {
  // Without the relative tolerance the flat-ground model's own range error (hills, body
  // pitch) reads as occlusion: pixels are removed, and every count agrees.
  const auto strict = Label("strict", "--occlusion_tolerance_fraction 0");
  ASSERT_EQ(strict.exit_code, 0) << strict.stderr_text;
  ASSERT_EQ(Label("off3", "--occlusion_check=false").exit_code, 0);
  const int64_t removed =
      Json(*dir_ + "/strict/manifest.json")["counts"]["occlusion"]["pixels_removed"].get<int64_t>();
  EXPECT_GT(removed, 0);
  EXPECT_NE(strict.stdout_text.find("occlusion check removed " + std::to_string(removed)),
            std::string::npos)
      << strict.stdout_text;
  const nlohmann::json e_strict = Evaluate("strict");
  const nlohmann::json e_off = Evaluate("off3");
  EXPECT_EQ(e_off["footprint"]["all"]["labeled"].get<int64_t>() -
                e_strict["footprint"]["all"]["labeled"].get<int64_t>(),
            removed);
}

TEST_F(Footprint, CheckOffLabelsLikeACheckThatRemovesNothing) {
  // Reading depth and running the check with an unreachable tolerance must not move a byte.
  ASSERT_EQ(Label("off2", "--occlusion_check=false").exit_code, 0);
  ASSERT_EQ(Label("wide", "--occlusion_tolerance_m 1000").exit_code, 0);
  EXPECT_EQ(Json(*dir_ + "/wide/manifest.json")["counts"]["occlusion"]["pixels_removed"], 0);
  for (const char* f : {"labels_imu/000030.png", "labels_imu_value/000030.tiff",
                        "velocity_mask/000030.tiff", "frames.csv"}) {
    EXPECT_EQ(io::FileChecksum(*dir_ + "/off2/" + f).value(),
              io::FileChecksum(*dir_ + "/wide/" + f).value())
        << f;
  }
}

TEST_F(Footprint, NoDepthTopicTurnsTheCheckOffAndSaysSo) {
  const auto r = Label("nodepth", "--topic_depth /no/such/depth");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const nlohmann::json occlusion = Json(*dir_ + "/nodepth/manifest.json")["counts"]["occlusion"];
  EXPECT_FALSE(occlusion["active"].get<bool>());
  EXPECT_NE(occlusion["note"].get<std::string>().find("no sensor_msgs/Image depth topic"),
            std::string::npos);
}

TEST_F(Footprint, MetricFootprintIsNarrowerAndMorePrecise) {
  // The thesis's rows (181 px at the bottom here) are ~2.4x the 1.4 m track; the metric
  // footprint paints the track itself, so more of its pixels land on driven ground.
  ASSERT_EQ(Label("thesis_fp", "--occlusion_check=false").exit_code, 0);
  const auto metric = Label("metric_fp", "--occlusion_check=false --footprint metric");
  ASSERT_EQ(metric.exit_code, 0) << metric.stderr_text;
  const nlohmann::json thesis = Evaluate("thesis_fp")["footprint"]["all"];
  const nlohmann::json narrow = Evaluate("metric_fp")["footprint"]["all"];
  EXPECT_GT(narrow["precision"].get<double>(), thesis["precision"].get<double>() + 0.2);
  EXPECT_LT(narrow["labeled"].get<int64_t>(), thesis["labeled"].get<int64_t>());
  EXPECT_GT(narrow["recall"].get<double>(), 0.5);
  const nlohmann::json settings = Json(*dir_ + "/metric_fp/manifest.json")["settings"];
  EXPECT_EQ(settings["footprint"], "metric");
  EXPECT_DOUBLE_EQ(settings["vehicle_width_m"].get<double>(), 1.4);
  // Twice the width: more pixels, and the rig's key is overridden by the flag.
  const auto wide =
      Label("metric_wide", "--occlusion_check=false --footprint metric --vehicle_width_m 2.8");
  ASSERT_EQ(wide.exit_code, 0) << wide.stderr_text;
  EXPECT_GT(Evaluate("metric_wide")["footprint"]["all"]["labeled"].get<int64_t>(),
            narrow["labeled"].get<int64_t>());
  const auto bad = Label("metric_bad", "--footprint wide");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.stderr_text.find("unknown --footprint 'wide'"), std::string::npos)
      << bad.stderr_text;
}

TEST_F(Footprint, LabelTimeGivesFeltPrecision) {
  ASSERT_EQ(Label("untimed", "--occlusion_check=false").exit_code, 0);
  const auto timed = Label("timed", "--occlusion_check=false --write_label_time");
  ASSERT_EQ(timed.exit_code, 0) << timed.stderr_text;
  // The time changes no other output, and only a timed run has labels_time/ and "felt".
  for (const char* f : {"labels_imu/000030.png", "labels_imu_value/000030.tiff", "frames.csv"}) {
    EXPECT_EQ(io::FileChecksum(*dir_ + "/untimed/" + f).value(),
              io::FileChecksum(*dir_ + "/timed/" + f).value())
        << f;
  }
  EXPECT_FALSE(io::FileExists(*dir_ + "/untimed/labels_time/000030.tiff"));
  EXPECT_FALSE(Evaluate("untimed").contains("felt"));
  const cv::Mat value =
      cv::imread(*dir_ + "/timed/labels_imu_value/000030.tiff", cv::IMREAD_UNCHANGED);
  const cv::Mat time = cv::imread(*dir_ + "/timed/labels_time/000030.tiff", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(time.type(), CV_32FC1);
  ASSERT_EQ(time.size(), value.size());
  int labeled = 0;
  for (int v = 0; v < time.rows; ++v) {
    for (int u = 0; u < time.cols; ++u) {
      ASSERT_EQ(std::isnan(time.at<float>(v, u)), std::isnan(value.at<float>(v, u)))
          << u << " " << v;
      labeled += std::isnan(time.at<float>(v, u)) ? 0 : 1;
    }
  }
  ASSERT_GT(labeled, 0);
  // The bottom row's centre is painted before the top of the label: the path goes away.
  float bottom = NAN, top = NAN;
  for (int v = time.rows - 1; v >= 0 && std::isnan(bottom); --v) bottom = time.at<float>(v, 128);
  for (int v = 0; v < time.rows && std::isnan(top); ++v) top = time.at<float>(v, 128);
  EXPECT_GT(bottom, 0.0f);
  EXPECT_GT(top, bottom);

  EXPECT_TRUE(Json(*dir_ + "/timed/manifest.json")["settings"]["label_time"].get<bool>());
  EXPECT_FALSE(Json(*dir_ + "/untimed/manifest.json")["settings"].contains("label_time"));
  const nlohmann::json e = Evaluate("timed");
  ASSERT_TRUE(e.contains("felt")) << e.dump();
  const auto& felt = e["felt"];
  EXPECT_DOUBLE_EQ(felt["vehicle_length_m"].get<double>(), 2.0);
  ASSERT_EQ(felt["bins"].size(), 4u);
  // The same pixels as the footprint's: every labeled pixel with truth has a time on the path.
  EXPECT_EQ(felt["all"]["timed"].get<int64_t>() + felt["untimed"].get<int64_t>(),
            e["footprint"]["all"]["labeled"].get<int64_t>());
  // The true rig and path paint where the robot was: about as precise as on the path at all.
  const double on_path = e["footprint"]["all"]["precision"].get<double>();
  EXPECT_GT(felt["all"]["precision"].get<double>(), on_path - 0.1);

  // Moved 2 s later, every label still lies on the path but behind where the robot was then.
  const std::string shifted = *dir_ + "/shifted";
  ASSERT_EQ(std::system(("cp -r " + *dir_ + "/timed " + shifted).c_str()), 0);
  for (int i = 0; i < 200; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "/labels_time/%06d.tiff", i);
    cv::Mat t = cv::imread(shifted + name, cv::IMREAD_UNCHANGED);
    if (t.empty()) continue;
    t += 2.0;
    ASSERT_TRUE(cv::imwrite(shifted + name, t));
  }
  const nlohmann::json moved = Evaluate("shifted");
  EXPECT_DOUBLE_EQ(moved["footprint"]["all"]["precision"].get<double>(), on_path);
  EXPECT_LT(moved["felt"]["all"]["precision"].get<double>(),
            0.5 * felt["all"]["precision"].get<double>());

  // Frames pair with the truth by index; a stamp that disagrees is an error naming both.
  const std::string restamped = *dir_ + "/restamped";
  ASSERT_EQ(std::system(("cp -r " + *dir_ + "/timed " + restamped +
                         " && sed -i "
                         "'s/^30,15000000/30,15000001/' " +
                         restamped + "/frames.csv")
                            .c_str()),
            0);
  const auto mismatch =
      RunRoughlabel("evaluate --allow_unpaired --gt " + Sim() + " --pred " + restamped);
  EXPECT_EQ(mismatch.exit_code, 1);
  EXPECT_NE(mismatch.stderr_text.find("000030.tiff: frame 30 has stamp 1500000103.0"),
            std::string::npos)
      << mismatch.stderr_text;

  // An earlier folder without the times is not resumed by a run that writes them.
  const auto refused = Label("untimed", "--occlusion_check=false --write_label_time");
  EXPECT_EQ(refused.exit_code, 1);
}

TEST_F(Footprint, EvaluateRefusesABadVehicleLength) {
  const auto r = RunRoughlabel("evaluate --allow_unpaired --gt " + Sim() + " --pred " + Sim() +
                               " --vehicle_length_m -1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("--vehicle_length_m"), std::string::npos) << r.stderr_text;
}

TEST_F(Footprint, EvaluateRefusesABadVehicleWidth) {
  const auto r = RunRoughlabel("evaluate --allow_unpaired --gt " + Sim() + " --pred " + Sim() +
                               " --vehicle_width_m 0");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("--vehicle_width_m"), std::string::npos) << r.stderr_text;
}

}  // namespace
}  // namespace roughlabel
