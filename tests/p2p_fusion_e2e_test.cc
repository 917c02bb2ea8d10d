// End-to-end tests of issue 20 part 1, point-to-plane labels from fused depth: on a small
// simulated session (truth from the noise-free depth) the fused labels with the true rig and
// trajectory agree better with the truth than the per-frame ones; without a trajectory or a
// calibration the default is per-frame (same bytes as --p2p_fusion=none); a fused folder
// records the fusion in its identity, so a per-frame run does not resume into it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "roughlabel/io/files.h"
#include "tests/test_util.h"

namespace roughlabel {
namespace {

using testing_util::MakeTempDir;
using testing_util::RunRoughlabel;

class P2PFusion : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(MakeTempDir("p2p_fusion_session"));
    const auto sim = RunRoughlabel(
        "simulate --duration_s 6 --camera_width 256 --camera_height 136 --camera_fx 150 "
        "--camera_fy 150 --truth_label_rows 75 --truth_p2p_source depth --seed 3 --out " +
        *dir_ + "/sim");
    ASSERT_EQ(sim.exit_code, 0) << sim.stderr_text;
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Sim() { return *dir_ + "/sim"; }
  static std::string Out(const std::string& name) { return *dir_ + "/" + name; }
  // The simulator's stereo noise at fx 150 (sigma = z^2 0.15 / (150 * 0.21)) is the label
  // default's model with this camera's fx: nothing to pass.
  static testing_util::CommandResult Label(const std::string& out, const std::string& extra) {
    return RunRoughlabel("label --bag " + Sim() +
                         "/session.bag --start_width_px 181 "
                         "--max_label_rows 75 --progress=false --overlays=false --plots=false "
                         "--threads 2 --p2p --out " +
                         Out(out) + " " + extra);
  }
  static std::string TruthRig() {
    return "--rig " + Sim() + "/truth/rig.yaml --trajectory " + Sim() + "/truth/trajectory.csv";
  }
  static nlohmann::json Json(const std::string& path) {
    return nlohmann::json::parse(io::ReadFile(path).value());
  }
  static nlohmann::json Evaluate(const std::string& label) {
    const std::string json = Out(label) + ".json";
    const auto r =
        RunRoughlabel("evaluate --allow_unpaired --skip_unpredicted --gt " + Sim() + " --pred " +
                      Out(label) + " --pred_subdir labels_p2p --json " + json);
    EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
    return Json(json);
  }
  static std::string* dir_;
};
std::string* P2PFusion::dir_ = nullptr;

TEST_F(P2PFusion, FusedDepthAgreesBetterWithTheNoiseFreeTruthThanPerFrame) {
  const auto per_frame = Label("per_frame", TruthRig() + " --p2p_fusion=none");
  ASSERT_EQ(per_frame.exit_code, 0) << per_frame.stderr_text;
  const auto fused = Label("fused", TruthRig());  // auto: a trajectory is given
  ASSERT_EQ(fused.exit_code, 0) << fused.stderr_text;
  const auto p = Evaluate("per_frame"), f = Evaluate("fused");
  const double p_iou = p["mean_iou"], f_iou = f["mean_iou"];
  const double p_acc = p["global_acc"], f_acc = f["global_acc"];
  EXPECT_GT(f_iou, p_iou + 0.02) << "per-frame " << p_iou << ", fused " << f_iou;
  // (The class-average accuracy is not better here: per-frame noise inflates the rough
  // classes' recall; docs/labeler.md.)
  EXPECT_GT(f_acc, p_acc) << "per-frame " << p_acc << ", fused " << f_acc;
  // The fused run says so in its identity and manifest; the per-frame one does not.
  const auto fm = Json(Out("fused") + "/manifest.json");
  const auto pm = Json(Out("per_frame") + "/manifest.json");
  EXPECT_EQ(fm["run_identity"]["settings"]["p2p"], "fused");
  EXPECT_EQ(fm["run_identity"]["settings"]["p2p_fusion"]["frames_after"], 12);
  EXPECT_TRUE(fm["settings"].contains("p2p_fusion"));
  EXPECT_EQ(pm["run_identity"]["settings"]["p2p"], true);
  EXPECT_FALSE(pm["run_identity"]["settings"].contains("p2p_fusion"));
  EXPECT_FALSE(pm["settings"].contains("p2p_fusion"));
  // A per-frame run does not resume into the fused folder.
  const auto into = Label("fused", TruthRig() + " --p2p_fusion=none");
  EXPECT_EQ(into.exit_code, 1);
  EXPECT_NE(into.stderr_text.find("p2p_fusion"), std::string::npos) << into.stderr_text;
}

TEST_F(P2PFusion, WithoutTrajectoryOrCalibrationTheDefaultIsPerFrame) {
  const std::string rig = "--rig " + Sim() + "/rig_nominal.yaml --max_frames 12";
  const auto by_default = Label("nominal_default", rig);
  ASSERT_EQ(by_default.exit_code, 0) << by_default.stderr_text;
  const auto none = Label("nominal_none", rig + " --p2p_fusion=none");
  ASSERT_EQ(none.exit_code, 0) << none.stderr_text;
  const auto window = Label("nominal_window", rig + " --p2p_fusion=window");
  ASSERT_EQ(window.exit_code, 0) << window.stderr_text;
  int compared = 0, differing = 0;
  for (int k = 0; k < 12; ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "/p2p_distance/%06d.tiff", k);
    const std::string a = Out("nominal_default") + name;
    if (!io::FileExists(a)) continue;
    ++compared;
    EXPECT_EQ(io::ReadFile(a).value(), io::ReadFile(Out("nominal_none") + name).value()) << a;
    if (io::ReadFile(a).value() != io::ReadFile(Out("nominal_window") + name).value()) ++differing;
  }
  EXPECT_GT(compared, 3);
  EXPECT_GT(differing, 0);  // --p2p_fusion=window fuses with dead reckoning too
  EXPECT_FALSE(Json(Out("nominal_default") + "/manifest.json")["settings"].contains("p2p_fusion"));
}

TEST_F(P2PFusion, ABadFusionValueIsRefused) {
  const auto r = Label("bad", TruthRig() + " --p2p_fusion=sometimes");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("--p2p_fusion 'sometimes'"), std::string::npos) << r.stderr_text;
  const auto range = Label("bad2", TruthRig() + " --p2p_fusion_frames_after=1000");
  EXPECT_EQ(range.exit_code, 1);
  EXPECT_NE(range.stderr_text.find("p2p_fusion_frames_after"), std::string::npos)
      << range.stderr_text;
}

}  // namespace
}  // namespace roughlabel
