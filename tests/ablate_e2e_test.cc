// `roughlabel ablate` end to end on small simulated sessions: the variants run, the scores
// against the truth are the ones the injected errors make, a rerun recomputes nothing and writes
// the same bytes, variants share one calibration, bad variants are refused with a reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "tests/test_util.h"

namespace roughlabel {
namespace {

using testing_util::MakeTempDir;
using testing_util::RunRoughlabel;
namespace fs = std::filesystem;

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void Write(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

// 8 s sessions with a 256 x 136 camera (and the labeler sized for it: the flags every
// variant starts from).
std::string QuickSessions(const std::string& dir, const std::string& seeds) {
  Write(dir + "/sim.flags",
        "--duration_s=8\n--camera_width=256\n--camera_height=136\n--camera_fx=150\n"
        "--camera_fy=150\n--truth_label_rows=75\n");
  return "--simulate_seeds " + seeds + " --simulate_flagfile " + dir +
         "/sim.flags --start_width_px 181 --max_label_rows 75 --jobs 2";
}

// results.csv as (session, variant, metric) -> value.
std::map<std::string, double> Values(const std::string& csv_path) {
  std::map<std::string, double> v;
  std::istringstream in(Read(csv_path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "session,variant,metric,value");
  while (std::getline(in, line)) {
    const size_t last = line.rfind(',');
    v[line.substr(0, last)] = std::stod(line.substr(last + 1));
  }
  return v;
}

TEST(Ablate, ScoresInjectedErrorsAndRerunsFromCache) {
  const std::string dir = MakeTempDir("ablate_scores");
  const std::string truth = "--calibrate=false\n--variant_rig=truth\n--variant_trajectory=truth\n";
  Write(dir + "/v/nominal.flags", "# the rig file as given\n--calibrate=false\n");
  Write(dir + "/v/offset_000.flags", truth + "--inject_time_offset_error_ms=0\n");
  Write(dir + "/v/offset_050.flags", truth + "--inject_time_offset_error_ms=50\n");
  Write(dir + "/v/pitch_1deg.flags", truth + "--inject_rotation_error_deg=1\n");
  Write(dir + "/v/raw_p2p.flags",
        "--calibrate=false\n--imu_filter=sma_raw\n--p2p\n--max_frames=4\n");
  const std::string args = "ablate " + QuickSessions(dir, "1,2") + " --variants " + dir +
                           "/v --out " + dir + "/out --sweep_x time_offset_error_ms";
  const auto first = RunRoughlabel(args);
  ASSERT_EQ(first.exit_code, 0) << first.stderr_text;
  const auto v = Values(dir + "/out/results.csv");
  for (const std::string s : {"seed_1", "seed_2"}) {
    // The truth reference is the true rig's labeling: with no error injected, equal.
    EXPECT_DOUBLE_EQ(v.at(s + ",offset_000,imu_agreement_pct"), 100.0);
    EXPECT_NEAR(v.at(s + ",offset_000,time_offset_error_ms"), 0.0, 1e-9);
    EXPECT_NEAR(v.at(s + ",offset_050,time_offset_error_ms"), 50.0, 1e-6);
    EXPECT_LT(v.at(s + ",offset_050,imu_agreement_pct"), 99.0);
    EXPECT_NEAR(v.at(s + ",pitch_1deg,rotation_error_deg"), 1.0, 1e-6);
    EXPECT_LT(v.at(s + ",pitch_1deg,imu_agreement_pct"), 99.0);
    // simulate's nominal rig: 2 deg, 5 cm and (offset 0 against 30 ms) 30 ms off.
    EXPECT_NEAR(v.at(s + ",nominal,rotation_error_deg"), 2.0, 1e-6);
    EXPECT_NEAR(v.at(s + ",nominal,translation_error_cm"), 5.0, 1e-6);
    EXPECT_NEAR(v.at(s + ",nominal,time_offset_error_ms"), 30.0, 1e-6);
    // The metric does not depend on the rig: the same eta^2 for every mean_smooth variant.
    EXPECT_DOUBLE_EQ(v.at(s + ",nominal,imu_terrain_eta2"),
                     v.at(s + ",offset_050,imu_terrain_eta2"));
    EXPECT_GT(v.at(s + ",nominal,imu_terrain_eta2"), 0.0);
    EXPECT_EQ(v.count(s + ",nominal,p2p_mean_iou_pct"), 0u);
    EXPECT_GT(v.at(s + ",raw_p2p,p2p_mean_iou_pct"), 0.0);
    // Footprint truth (issue 20): the nominal rig's 2 deg error ends its labels short of the
    // driven ground the true rig's reach.
    EXPECT_GT(v.at(s + ",offset_000,footprint_precision_pct"), 0.0);
    EXPECT_LE(v.at(s + ",offset_000,footprint_precision_pct"), 100.0);
    EXPECT_GT(v.at(s + ",offset_000,footprint_recall_pct"),
              v.at(s + ",nominal,footprint_recall_pct"));
    // Felt precision: a 1 deg pitch error paints the far labels at the wrong range.
    EXPECT_GT(v.at(s + ",offset_000,felt_precision_pct"), 0.0);
    EXPECT_LT(v.at(s + ",pitch_1deg,felt_precision_pct"),
              v.at(s + ",offset_000,felt_precision_pct"));
  }
  const std::string md = Read(dir + "/out/results.md");
  EXPECT_NE(md.find("| offset_000 | **100.0 ± 0.000** |"), std::string::npos) << md;
  for (const char* plot :
       {"imu_agreement_pct.png", "sweep_imu_agreement_pct.png", "p2p_mean_iou_pct.png",
        "rotation_error_deg.png", "sweep_footprint_precision_pct.png"}) {
    EXPECT_TRUE(fs::exists(dir + "/out/plots/" + plot)) << plot;
  }
  EXPECT_FALSE(fs::exists(dir + "/out/plots/sweep_rotation_error_deg.png"));

  // A rerun: nothing runs again, the same bytes.
  const std::string csv = Read(dir + "/out/results.csv");
  const std::string png = Read(dir + "/out/plots/imu_agreement_pct.png");
  const auto again = RunRoughlabel(args);
  ASSERT_EQ(again.exit_code, 0) << again.stderr_text;
  EXPECT_EQ(again.stderr_text.find(" ran)"), std::string::npos) << again.stderr_text;
  EXPECT_NE(again.stderr_text.find("(cached)"), std::string::npos) << again.stderr_text;
  EXPECT_EQ(Read(dir + "/out/results.csv"), csv);
  EXPECT_EQ(Read(dir + "/out/results.md"), md);
  EXPECT_EQ(Read(dir + "/out/plots/imu_agreement_pct.png"), png);

  // A variant against another (--reference VARIANT): offset_000 is its own reference.
  const auto against =
      RunRoughlabel(args + " --reference offset_000 --results_dir " + dir + "/vs_offset_000");
  ASSERT_EQ(against.exit_code, 0) << against.stderr_text;
  const auto w = Values(dir + "/vs_offset_000/results.csv");
  EXPECT_EQ(w.count("seed_1,offset_000,imu_agreement_pct"), 0u);
  EXPECT_DOUBLE_EQ(w.at("seed_1,offset_050,imu_agreement_pct"),
                   v.at("seed_1,offset_050,imu_agreement_pct"));
}

TEST(Ablate, VariantsShareOneCalibration) {
  const std::string dir = MakeTempDir("ablate_calibration");
  Write(dir + "/v/cal_a.flags", "--calibrate=true\n");
  Write(dir + "/v/cal_b.flags", "--calibrate=true\n--imu_window=100\n");
  Write(dir + "/v/nominal.flags", "--calibrate=false\n");
  // Large enough for the calibration's feature tracks (as batch_e2e_test's calibrated batch).
  Write(dir + "/sim.flags",
        "--duration_s=10\n--rest_s=0.5\n--camera_width=512\n--camera_height=272\n"
        "--camera_fx=300\n--camera_fy=300\n--truth_label_rows=150\n"
        "--truth_p2p_source=heightmap\n");  // no p2p scored: the fast truth
  const std::string sessions = "--simulate_seeds 2 --simulate_flagfile " + dir +
                               "/sim.flags --start_width_px 362 --max_label_rows 150 --jobs 2";
  const auto r =
      RunRoughlabel("ablate " + sessions + " --variants " + dir + "/v/cal_a.flags," + dir +
                    "/v/cal_b.flags," + dir + "/v/nominal.flags --out " + dir + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  int calibrations = 0;
  for (const auto& e : fs::directory_iterator(dir + "/out/cache/calibration/seed_2")) {
    calibrations += fs::exists(e.path() / "C.yaml") ? 1 : 0;
  }
  EXPECT_EQ(calibrations, 1);
  const auto v = Values(dir + "/out/results.csv");
  EXPECT_DOUBLE_EQ(v.at("seed_2,cal_a,rotation_error_deg"),
                   v.at("seed_2,cal_b,rotation_error_deg"));
  EXPECT_LT(v.at("seed_2,cal_a,rotation_error_deg"),
            0.5 * v.at("seed_2,nominal,rotation_error_deg"));
  EXPECT_GT(v.at("seed_2,cal_a,imu_agreement_pct"), v.at("seed_2,nominal,imu_agreement_pct"));
}

TEST(Ablate, RefusesBadVariants) {
  const std::string dir = MakeTempDir("ablate_bad");
  Write(dir + "/typo.flags", "--calibrate=false\n--imu_filtr=sma_raw\n");
  Write(dir + "/calib_inject.flags", "--calibrate=true\n--inject_rotation_error_deg=1\n");
  Write(dir + "/ok.flags", "--calibrate=false\n");
  Write(dir + "/bad_value.flags", "--imu_window=many\n");
  Write(dir + "/empty/readme.txt", "no flagfiles here\n");
  const std::string base = "ablate --simulate_seeds 1 --out " + dir + "/out --variants ";
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {base + dir + "/typo.flags", "typo.flags:2: unknown flag --imu_filtr"},
      {base + dir + "/calib_inject.flags", "give --calibrate=false with those"},
      {base + dir + "/bad_value.flags", "bad_value.flags: a flag has a bad value"},
      {base + dir + "/empty", "holds no *.flags file"},
      {base + dir + "/missing.flags", "missing.flags does not exist"},
      {base + dir + "/ok.flags --reference nope", "neither `truth` nor a variant"},
      {base + dir + "/ok.flags," + dir + "/ok.flags", "two variants are named `ok`"},
      {base + dir + "/ok.flags --sweep_x speed", "`sweep_x` 'speed' is not a metric"},
      {"ablate --simulate_seeds 1,1 --out " + dir + "/out --variants " + dir + "/ok.flags",
       "seed 1 is given twice"},
      {"ablate --out " + dir + "/out --variants " + dir + "/ok.flags", "--simulate_seeds"},
  };
  for (const Case& c : cases) {
    const auto r = RunRoughlabel(c.args);
    EXPECT_EQ(r.exit_code, 1) << c.args;
    EXPECT_NE(r.stderr_text.find(c.message), std::string::npos) << c.args << "\n" << r.stderr_text;
  }
  EXPECT_FALSE(fs::exists(dir + "/out/sessions"));  // refused before anything ran
}

}  // namespace
}  // namespace roughlabel
