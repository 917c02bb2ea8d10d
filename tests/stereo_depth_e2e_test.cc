// End-to-end tests of issue 18's stereo depth: `simulate --depth_output stereo|both` publishes
// a right camera image with its CameraInfo (P[3] = -fx B); `label --p2p` on a rig naming the
// right image and no depth topic computes depth with SGBM at read and labels from it, scored
// against the terrain truth beside the labels from the depth topic. Bad stereo configurations
// are refused with a reason and no output.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "roughlabel/io/files.h"
#include "roughlabel/io/rig_io.h"
#include "tests/test_util.h"

namespace roughlabel {
namespace {

using testing_util::MakeTempDir;
using testing_util::RunRoughlabel;

constexpr char kSmall[] =
    " --duration_s 4 --rest_s 0.5 --camera_width 256 --camera_height 136 --camera_fx 150 "
    "--camera_fy 150 --truth_label_rows 75 --seed 3";

std::string LabelArgs(const std::string& session, const std::string& rig, const std::string& out) {
  return "label --bag " + session + "/session.bag --rig " + rig + " --trajectory " + session +
         "/truth/trajectory.csv --p2p --start_width_px 181 --max_label_rows 75 --plots=false "
         "--progress=false --overlays=false --threads 2 --out " +
         out;
}

class StereoDepth : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(MakeTempDir("stereo"));
    for (const std::string output : {"both", "stereo"}) {
      const auto sim = RunRoughlabel("simulate --out " + *dir_ + "/" + output + kSmall +
                                     " --depth_output " + output);
      ASSERT_EQ(sim.exit_code, 0) << sim.stderr_text;
    }
    // The same pair through a lens: both images raw, rectified at read before matching.
    const auto lens = RunRoughlabel("simulate --out " + *dir_ + "/stereo_lens" + kSmall +
                                    " --depth_output stereo --camera_model plumb_bob "
                                    "--camera_distortion=-0.3,0.08,0.001,-0.001");
    ASSERT_EQ(lens.exit_code, 0) << lens.stderr_text;
    // The same drive labelled from the depth topic (`both`: a rig naming depth uses it) and
    // from the stereo pair.
    const std::string d = *dir_;
    const auto depth =
        RunRoughlabel(LabelArgs(d + "/both", d + "/both/truth/rig.yaml", d + "/labels_depth"));
    ASSERT_EQ(depth.exit_code, 0) << depth.stderr_text;
    const auto stereo =
        RunRoughlabel(LabelArgs(d + "/stereo", d + "/stereo/truth/rig.yaml", d + "/labels_stereo"));
    ASSERT_EQ(stereo.exit_code, 0) << stereo.stderr_text;
    const auto stereo_lens = RunRoughlabel(LabelArgs(
        d + "/stereo_lens", d + "/stereo_lens/truth/rig.yaml", d + "/labels_stereo_lens"));
    ASSERT_EQ(stereo_lens.exit_code, 0) << stereo_lens.stderr_text;
  }
  static void TearDownTestSuite() { delete dir_; }
  static nlohmann::json Evaluate(const std::string& args) {
    const auto r = RunRoughlabel("evaluate " + args + " --json");
    EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
    return r.exit_code == 0 ? nlohmann::json::parse(r.stdout_text) : nlohmann::json();
  }
  static std::string* dir_;
};
std::string* StereoDepth::dir_ = nullptr;

TEST_F(StereoDepth, SimulatesAPairAndLabelsP2PFromIt) {
  const std::string d = *dir_;
  // The stereo session publishes the right camera and no depth; its rigs say so.
  const auto inspect = RunRoughlabel("inspect " + d + "/stereo/session.bag --json");
  ASSERT_EQ(inspect.exit_code, 0) << inspect.stderr_text;
  const std::string topics = inspect.stdout_text;
  EXPECT_NE(topics.find("/camera/right/image_rect_color"), std::string::npos) << topics;
  EXPECT_NE(topics.find("/camera/right/camera_info"), std::string::npos) << topics;
  EXPECT_EQ(topics.find("/camera/depth"), std::string::npos) << topics;
  const std::string rig = io::ReadFile(d + "/stereo/rig_nominal.yaml").value();
  EXPECT_NE(rig.find("right_image: /camera/right/image_rect_color"), std::string::npos) << rig;
  EXPECT_NE(rig.find("depth: \"\""), std::string::npos) << rig;
  // `inspect --rig` checks the pair and reports the baseline.
  const auto rig_check =
      RunRoughlabel("inspect " + d + "/stereo/session.bag --rig " + d + "/stereo/rig_nominal.yaml");
  ASSERT_EQ(rig_check.exit_code, 0) << rig_check.stderr_text;
  EXPECT_NE(rig_check.stdout_text.find("baseline 0.2100 m"), std::string::npos)
      << rig_check.stdout_text;
  EXPECT_NE(rig_check.stdout_text.find("rig topics: ok"), std::string::npos)
      << rig_check.stdout_text;
  // Same seed, same world and truth whatever the depth output.
  EXPECT_EQ(io::ReadFile(d + "/both/truth/terrain_p2p_class/000010.png").value(),
            io::ReadFile(d + "/stereo/truth/terrain_p2p_class/000010.png").value());

  // The IMU labels do not depend on where depth comes from.
  const nlohmann::json imu = Evaluate("--gt " + d + "/labels_depth --pred " + d + "/labels_stereo");
  EXPECT_EQ(imu["global_acc"].get<double>(), 1.0);
  // The manifest names the stereo source.
  const auto manifest =
      nlohmann::json::parse(io::ReadFile(d + "/labels_stereo/manifest.json").value());
  EXPECT_EQ(manifest["settings"]["stereo_depth_from"].get<std::string>().rfind(
                "stereo /camera/right/image_rect_color (B 0.21 m", 0),
            0u)
      << manifest["settings"].dump();
  EXPECT_TRUE(std::filesystem::exists(d + "/labels_stereo/labels_p2p/000010.png"));
  // The occlusion check uses the pair's depth with --p2p, and says why it is off without.
  const nlohmann::json occlusion = manifest["counts"]["occlusion"];
  EXPECT_TRUE(occlusion["active"].get<bool>()) << occlusion.dump();
  EXPECT_EQ(occlusion["note"].get<std::string>().rfind("on: depth from the stereo ", 0), 0u)
      << occlusion.dump();
  EXPECT_GT(occlusion["frames_checked"].get<int>(), 0);
  // A changed identity value: a folder labeled before the check ran on stereo depth (then
  // occlusion_check = true, the check off) is not resumed with frames labeled both ways.
  EXPECT_EQ(manifest["run_identity"]["settings"]["occlusion_check"], "stereo_depth")
      << manifest["run_identity"]["settings"].dump();
  const auto imu_only = RunRoughlabel(
      "label --bag " + d + "/stereo/session.bag --rig " + d +
      "/stereo/truth/rig.yaml --plots=false --progress=false --overlays=false --out " + d +
      "/labels_stereo_imu");
  ASSERT_EQ(imu_only.exit_code, 0) << imu_only.stderr_text;
  const nlohmann::json off = nlohmann::json::parse(
      io::ReadFile(d + "/labels_stereo_imu/manifest.json").value())["counts"]["occlusion"];
  EXPECT_FALSE(off["active"].get<bool>());
  EXPECT_NE(off["note"].get<std::string>().find("only with --p2p"), std::string::npos)
      << off.dump();

  // p2p against the terrain truth: stereo beside the depth topic. At 256 x 136 (fx 150 px,
  // B 0.21 m) the label rows' disparity is only 3-12 px: stereo depth's median error is
  // 6.7 cm at 0-5 m against the depth topic's 4.5 cm (stereo_depth_bench on this session),
  // which adds false rough calls. Measured 2026-12-22: global accuracy 0.923 from stereo, 0.939
  // from the depth topic, coverage 0.999 both; through plumb_bob 0.900, coverage 0.994. Held:
  // within 0.05 (about 3x the measured gaps; the outputs are deterministic), coverage > 0.95.
  const std::string scored = " --pred_subdir labels_p2p --allow_unpaired --skip_unpredicted";
  const nlohmann::json from_depth =
      Evaluate("--gt " + d + "/both --pred " + d + "/labels_depth" + scored);
  const nlohmann::json from_stereo =
      Evaluate("--gt " + d + "/stereo --pred " + d + "/labels_stereo" + scored);
  std::cerr << "p2p depth topic: acc " << from_depth["global_acc"] << " coverage "
            << from_depth["coverage"]["fraction"] << "; stereo: acc " << from_stereo["global_acc"]
            << " coverage " << from_stereo["coverage"]["fraction"] << "\n";
  EXPECT_GT(from_stereo["coverage"]["fraction"].get<double>(), 0.95);
  EXPECT_NEAR(from_stereo["global_acc"].get<double>(), from_depth["global_acc"].get<double>(),
              0.05);

  // Through a plumb_bob lens: both images are rectified before SGBM, so the labels score as
  // the pinhole pair's (a pair matched raw would lose most matches away from the centre).
  const nlohmann::json from_lens =
      Evaluate("--gt " + d + "/stereo_lens --pred " + d + "/labels_stereo_lens" + scored);
  std::cerr << "p2p stereo through plumb_bob: acc " << from_lens["global_acc"] << " coverage "
            << from_lens["coverage"]["fraction"] << "\n";
  EXPECT_NEAR(from_lens["global_acc"].get<double>(), from_stereo["global_acc"].get<double>(), 0.03);
  EXPECT_GT(from_lens["coverage"]["fraction"].get<double>(),
            from_stereo["coverage"]["fraction"].get<double>() - 0.05);
  const auto lens_manifest =
      nlohmann::json::parse(io::ReadFile(d + "/labels_stereo_lens/manifest.json").value());
  EXPECT_EQ(lens_manifest["settings"]["rectified_from"].get<std::string>().rfind("plumb_bob", 0),
            0u);
}

TEST_F(StereoDepth, BadStereoConfigurationsAreRefused) {
  const std::string d = *dir_;
  const std::string rig = io::ReadFile(d + "/stereo/truth/rig.yaml").value();
  auto refused = [&](const std::string& from, const std::string& to, const std::string& what) {
    std::string edited = rig;
    const size_t at = edited.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    edited.replace(at, from.size(), to);
    const std::string path = d + "/bad_" + std::to_string(std::hash<std::string>()(what)) + ".yaml";
    ASSERT_TRUE(io::WriteFileAtomic(path, edited).ok());
    const std::string out = d + "/bad_out_" + std::to_string(std::hash<std::string>()(what));
    const auto r = RunRoughlabel(LabelArgs(d + "/stereo", path, out));
    EXPECT_EQ(r.exit_code, 1) << what;
    EXPECT_NE(r.stderr_text.find(what), std::string::npos) << r.stderr_text;
    EXPECT_FALSE(std::filesystem::exists(out + "/manifest.json")) << what;
  };
  // The rig names a right image the bag does not have.
  refused("right_image: /camera/right/image_rect_color", "right_image: /camera/rihgt/image",
          "right image topic /camera/rihgt/image");
  // The right CameraInfo is the left's (P[3] = 0: no baseline).
  refused("right_camera_info: /camera/right/camera_info",
          "right_camera_info: /camera/left/camera_info", "gives no baseline");
  // A right CameraInfo topic the bag lacks.
  refused("right_camera_info: /camera/right/camera_info", "right_camera_info: /nothing",
          "no CameraInfo on /nothing");
  // The simulator refuses a zero baseline and an unknown depth output.
  const auto zero = RunRoughlabel("simulate --out " + d + "/zero" + kSmall +
                                  " --depth_output stereo --stereo_baseline_m 0");
  EXPECT_EQ(zero.exit_code, 1);
  EXPECT_NE(zero.stderr_text.find("--stereo_baseline_m"), std::string::npos) << zero.stderr_text;
  const auto unknown =
      RunRoughlabel("simulate --out " + d + "/unknown" + kSmall + " --depth_output lidar");
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.stderr_text.find("--depth_output"), std::string::npos) << unknown.stderr_text;
}

// `calibrate` takes its front end's depth from the pair too: on the calibration test's
// session (tests/calibrate_e2e_test.cc) with the right camera instead of depth, the rotation
// and offset are recovered within that test's bounds (measured by hand 2026-12-22: 0.119 deg,
// -0.11 ms, from 2.0 deg and 35 ms; docs/labeler.md).
TEST(StereoCalibrate, RecoversOffsetAndRotationFromStereoDepth) {
  const std::string dir = MakeTempDir("stereo_calibrate");
  const auto sim = RunRoughlabel(
      "simulate --out " + dir +
      "/sim --seed 3 --duration_s 20 --rest_s 0.5 --camera_width 512 --camera_height 272 "
      "--camera_fx 300 --camera_fy 300 --truth_label_rows 150 --time_offset_s 0.035 "
      "--truth_p2p_source heightmap --depth_output stereo");
  ASSERT_EQ(sim.exit_code, 0) << sim.stderr_text;
  const auto cal = RunRoughlabel("calibrate --bag " + dir + "/sim/session.bag --rig " + dir +
                                 "/sim/rig_nominal.yaml --out " + dir + "/cal/C.yaml --threads 2");
  ASSERT_EQ(cal.exit_code, 0) << cal.stderr_text;
  const auto truth = io::LoadRig(dir + "/sim/truth/rig.yaml");
  const auto c = io::LoadRig(dir + "/cal/C.yaml");
  ASSERT_TRUE(truth.ok() && c.ok());
  EXPECT_LT(std::abs(c->time_offset_s - truth->time_offset_s), 0.003);
  const double deg =
      Eigen::AngleAxisd(c->cam_from_robot.rotation() * truth->cam_from_robot.rotation().transpose())
          .angle() *
      180.0 / M_PI;
  EXPECT_LT(deg, 0.4);
  const auto report =
      nlohmann::json::parse(io::ReadFile(dir + "/cal/calibration_report.json").value());
  EXPECT_EQ(report["frames_with_depth"].get<int>(), report["frames"].get<int>());
}

}  // namespace
}  // namespace roughlabel
