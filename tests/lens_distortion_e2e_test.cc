// End-to-end tests of issue 18's lens distortion: `simulate --camera_model` publishes raw
// (distorted) images and depth with the model and D in CameraInfo; `label` and the frames
// extraction rectify them at read into the pinhole camera, so the IMU labels are those of the
// same drive seen through a rectified camera, and p2p from the rectified depth scores as the
// pinhole session's. `inspect` accepts the known models; bad lens flags are refused.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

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

class LensDistortion : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(MakeTempDir("lens"));
    for (const auto& [name, lens] : std::vector<std::pair<std::string, std::string>>{
             {"pinhole", ""},
             {"plumb_bob", " --camera_model plumb_bob --camera_distortion=-0.3,0.08,0.001,-0.001"},
             {"equidistant",
              " --camera_model equidistant --camera_distortion=0.05,-0.01,0.002,0"}}) {
      const auto sim = RunRoughlabel("simulate --out " + *dir_ + "/" + name + kSmall + lens);
      ASSERT_EQ(sim.exit_code, 0) << sim.stderr_text;
      const auto label = RunRoughlabel(
          "label --bag " + *dir_ + "/" + name + "/session.bag --rig " + *dir_ + "/" + name +
          "/truth/rig.yaml --trajectory " + *dir_ + "/" + name +
          "/truth/trajectory.csv --p2p --start_width_px 181 --max_label_rows 75 --plots=false "
          "--progress=false --threads 2 --out " +
          *dir_ + "/labels_" + name + " --frames " + *dir_ + "/frames_" + name);
      ASSERT_EQ(label.exit_code, 0) << label.stderr_text;
    }
  }
  static void TearDownTestSuite() { delete dir_; }
  static nlohmann::json Evaluate(const std::string& args) {
    const auto r = RunRoughlabel("evaluate " + args + " --json");
    EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
    return r.exit_code == 0 ? nlohmann::json::parse(r.stdout_text) : nlohmann::json();
  }
  static std::string* dir_;
};
std::string* LensDistortion::dir_ = nullptr;

TEST_F(LensDistortion, LabelsRelabelsAndInspectThroughALens) {
  const std::string d = *dir_;
  const nlohmann::json pinhole_p2p = Evaluate("--gt " + d + "/pinhole --pred " + d +
                                              "/labels_pinhole --pred_subdir labels_p2p "
                                              "--allow_unpaired --skip_unpredicted");
  for (const std::string name : {"plumb_bob", "equidistant"}) {
    // The same drive (seed) through another lens: the IMU labels depend on the rectified
    // camera only, so they are the pinhole session's pixel for pixel.
    const nlohmann::json imu =
        Evaluate("--gt " + d + "/labels_pinhole --pred " + d + "/labels_" + name);
    EXPECT_EQ(imu["global_acc"].get<double>(), 1.0) << name;
    EXPECT_GT(imu["pixels"].get<int64_t>(), 100000) << name;
    // p2p from depth resampled at the nearest raw pixel: within 2 points of the pinhole's.
    const nlohmann::json p2p =
        Evaluate("--gt " + d + "/" + name + " --pred " + d + "/labels_" + name +
                 " --pred_subdir labels_p2p --allow_unpaired "
                 "--skip_unpredicted");
    EXPECT_NEAR(p2p["global_acc"].get<double>(), pinhole_p2p["global_acc"].get<double>(), 0.02)
        << name;
    EXPECT_GT(p2p["coverage"]["fraction"].get<double>(), 0.97) << name;
    // The images written (frames folder, linked as images/) are rectified: close to the
    // pinhole render (mean |difference| 4.6 grey levels: two bilinear resamplings of a fine
    // texture), unlike the raw frames in the bag (15-19).
    const auto rectified = io::ReadImage(d + "/labels_" + name + "/images/000020.png");
    const auto pinhole = io::ReadImage(d + "/labels_pinhole/images/000020.png");
    ASSERT_TRUE(rectified.ok() && pinhole.ok());
    const cv::Rect inner(16, 16, pinhole->cols - 32, pinhole->rows - 32);
    const double mean_diff =
        cv::norm((*rectified)(inner), (*pinhole)(inner), cv::NORM_L1) / (inner.area() * 3.0);
    EXPECT_LT(mean_diff, 8.0) << name;
    // The manifests say what was rectified, and the frames folder holds rectified frames.
    const auto manifest =
        nlohmann::json::parse(io::ReadFile(d + "/labels_" + name + "/manifest.json").value());
    EXPECT_EQ(manifest["settings"]["rectified_from"].get<std::string>().rfind(name, 0), 0u)
        << manifest["settings"].dump();
    const auto frames =
        nlohmann::json::parse(io::ReadFile(d + "/frames_" + name + "/manifest.json").value());
    EXPECT_TRUE(frames["identity"].contains("rectified_from")) << frames.dump();
  }
  const auto pinhole_manifest =
      nlohmann::json::parse(io::ReadFile(d + "/labels_pinhole/manifest.json").value());
  EXPECT_FALSE(pinhole_manifest["settings"].contains("rectified_from"));

  // A relabel from the rectified frames folder gives the same labels. (One test: each test
  // process simulates and labels the three sessions again.)
  const auto relabel = RunRoughlabel(
      "label --bag " + d + "/plumb_bob/session.bag --rig " + d +
      "/plumb_bob/truth/rig.yaml --trajectory " + d +
      "/plumb_bob/truth/trajectory.csv --start_width_px 181 --max_label_rows 75 --plots=false "
      "--progress=false --overlays=false --occlusion_check=false --out " +
      d + "/relabel --frames " + d + "/frames_plumb_bob");
  ASSERT_EQ(relabel.exit_code, 0) << relabel.stderr_text;
  const nlohmann::json relabeled =
      Evaluate("--gt " + d + "/labels_plumb_bob --pred " + d + "/relabel");
  EXPECT_EQ(relabeled["global_acc"].get<double>(), 1.0);

  // `inspect --rig` accepts the known models.
  for (const std::string name : {"plumb_bob", "equidistant"}) {
    const auto r = RunRoughlabel("inspect " + d + "/" + name + "/session.bag --rig " + d + "/" +
                                 name + "/rig_nominal.yaml");
    ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
    EXPECT_NE(r.stdout_text.find("distortion " + name), std::string::npos) << r.stdout_text;
    EXPECT_NE(r.stdout_text.find("rectified at read"), std::string::npos) << r.stdout_text;
    EXPECT_NE(r.stdout_text.find("rig topics: ok"), std::string::npos) << r.stdout_text;
  }
}

TEST_F(LensDistortion, TheRigsLensRectifiesWhenTheBagHasNoCameraInfo) {
  // A bag without CameraInfo (the rig names a topic the bag lacks) and the plumb_bob session's
  // lens in the rig (Kalibr's distortion_model / distortion_coeffs, here in our YAML): the same
  // rectification as from the CameraInfo, so the same images and labels byte for byte
  // (CameraInfo's P is its K in the simulator, and the rig's camera is that K).
  const std::string d = *dir_;
  auto rig = io::LoadRig(d + "/plumb_bob/truth/rig.yaml");
  ASSERT_TRUE(rig.ok()) << rig.status().message();
  rig->topics.camera_info = "/no/camera_info";
  rig->distortion_model = "radtan";
  rig->distortion_coeffs = {-0.3, 0.08, 0.001, -0.001};
  ASSERT_TRUE(io::SaveRig(*rig, d + "/rig_lens.yaml", "").ok());
  rig->distortion_model.clear();
  rig->distortion_coeffs.clear();
  ASSERT_TRUE(io::SaveRig(*rig, d + "/rig_no_lens.yaml", "").ok());
  for (const std::string name : {"rig_lens", "rig_no_lens"}) {
    const auto label = RunRoughlabel(
        "label --bag " + d + "/plumb_bob/session.bag --rig " + d + "/" + name +
        ".yaml --trajectory " + d +
        "/plumb_bob/truth/trajectory.csv --start_width_px 181 --max_label_rows 75 --plots=false "
        "--progress=false --overlays=false --threads 2 --out " +
        d + "/labels_" + name);
    ASSERT_EQ(label.exit_code, 0) << label.stderr_text;
  }
  for (const char* frame : {"000005", "000020"}) {
    const std::string image = std::string("/images/") + frame + ".png";
    const auto from_info = io::ReadFile(d + "/labels_plumb_bob" + image);
    const auto from_rig = io::ReadFile(d + "/labels_rig_lens" + image);
    const auto raw = io::ReadFile(d + "/labels_rig_no_lens" + image);
    ASSERT_TRUE(from_info.ok() && from_rig.ok() && raw.ok()) << frame;
    EXPECT_EQ(*from_rig, *from_info) << frame;
    EXPECT_NE(*raw, *from_info) << frame;  // without a lens: the raw frame
  }
  const nlohmann::json imu =
      Evaluate("--gt " + d + "/labels_plumb_bob --pred " + d + "/labels_rig_lens");
  EXPECT_EQ(imu["global_acc"].get<double>(), 1.0);
  const auto manifest =
      nlohmann::json::parse(io::ReadFile(d + "/labels_rig_lens/manifest.json").value());
  EXPECT_EQ(manifest["settings"]["rectified_from"].get<std::string>().rfind("plumb_bob", 0), 0u)
      << manifest["settings"].dump();

  // `inspect --rig` says the rig's lens will rectify the frames.
  const auto inspect =
      RunRoughlabel("inspect " + d + "/plumb_bob/session.bag --rig " + d + "/rig_lens.yaml");
  ASSERT_EQ(inspect.exit_code, 0) << inspect.stderr_text;
  EXPECT_NE(inspect.stdout_text.find("none: the rig's camera is used"), std::string::npos)
      << inspect.stdout_text;
  EXPECT_NE(inspect.stdout_text.find("distortion radtan [-0.3, 0.08, 0.001, -0.001]: rectified "
                                     "at read"),
            std::string::npos)
      << inspect.stdout_text;

  // A lens model roughlabel does not know is refused, naming the rig's keys.
  rig->distortion_model = "fov";
  rig->distortion_coeffs = {0.9};
  ASSERT_TRUE(io::SaveRig(*rig, d + "/rig_fov.yaml", "").ok());
  const auto fov = RunRoughlabel("label --bag " + d + "/plumb_bob/session.bag --rig " + d +
                                 "/rig_fov.yaml --progress=false --out " + d + "/labels_fov");
  EXPECT_EQ(fov.exit_code, 1);
  EXPECT_NE(fov.stderr_text.find("distortion_model"), std::string::npos) << fov.stderr_text;
  EXPECT_NE(fov.stderr_text.find("fov"), std::string::npos) << fov.stderr_text;
}

TEST(LensDistortionFlags, BadLensFlagsAreRefused) {
  const std::string out = MakeTempDir("lens_bad") + "/sim";
  for (const auto& [flags, expect] : std::vector<std::pair<std::string, std::string>>{
           {"--camera_model kannala_brandt --camera_distortion 0.1,0,0,0", "--camera_model"},
           {"--camera_model plumb_bob", "--camera_distortion"},
           {"--camera_distortion 0.1,0,0,0", "--camera_distortion"},
           {"--camera_model plumb_bob --camera_distortion 0.1,x,0,0", "'x' is not a number"},
           {"--camera_model equidistant --camera_distortion 0.1,0", "takes 4 coefficients"}}) {
    const auto r = RunRoughlabel("simulate --out " + out + kSmall + " " + flags);
    EXPECT_EQ(r.exit_code, 1) << flags;
    EXPECT_NE(r.stderr_text.find(expect), std::string::npos) << flags << ": " << r.stderr_text;
    EXPECT_FALSE(io::FileExists(out + "/session.bag")) << flags;
  }
}

}  // namespace
}  // namespace roughlabel
