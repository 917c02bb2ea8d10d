// End-to-end: `roughlabel batch` over small simulated sessions and one broken bag: the failure
// is recorded and the others finish; a rerun redoes nothing; shards + merge equal one run; a
// run killed with SIGKILL resumes to the same bytes; a changed label flag relabels without
// recalibrating; a remounted camera is flagged by the consistency check.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "roughlabel/io/files.h"
#include "tests/test_util.h"

namespace roughlabel {
namespace {

namespace fs = std::filesystem;
using testing_util::MakeTempDir;
using testing_util::RunRoughlabel;
using testing_util::RunShell;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every regular file under `dir` (relative path -> contents), with the folder the batch made
// it in (`made_in`, default `dir`) and the wall times masked: a JSON number under a key ending in
// `_time_s` or named `seconds`, and the calibration text report's timing lines.
std::map<std::string, std::string> Tree(const std::string& dir, std::string made_in = "") {
  if (made_in.empty()) made_in = dir;
  std::map<std::string, std::string> out;
  const std::regex times("\"(\\w*_time_s|seconds)\": [-0-9.e+]+");
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file() || e.is_symlink()) continue;
    const std::string rel = fs::relative(e.path(), dir).string();
    std::string text = Slurp(e.path().string());
    for (size_t at = text.find(made_in); at != std::string::npos; at = text.find(made_in, at)) {
      text.replace(at, made_in.size(), "<DIR>");
    }
    if (e.path().extension() == ".json") text = std::regex_replace(text, times, "\"$1\": 0");
    if (e.path().extension() == ".txt" && rel.find("calibration_report") != std::string::npos) {
      std::istringstream lines(text);
      std::string line, kept;
      while (std::getline(lines, line)) {
        if (line.find(" s") == std::string::npos && line.find("time") == std::string::npos) {
          kept += line + "\n";
        }
      }
      text = kept;
    }
    out[rel] = text;
  }
  return out;
}

void ExpectSameTrees(const std::string& a, const std::string& b) {
  const auto ta = Tree(a), tb = Tree(b);
  for (const auto& [rel, text] : ta) {
    const auto it = tb.find(rel);
    if (it == tb.end()) {
      ADD_FAILURE() << rel << " is in " << a << " but not in " << b;
      continue;
    }
    EXPECT_TRUE(text == it->second) << rel << " differs between " << a << " and " << b;
  }
  for (const auto& [rel, text] : tb) {
    EXPECT_TRUE(ta.count(rel)) << rel << " is in " << b << " but not in " << a;
  }
}

nlohmann::json ReadJson(const std::string& path) {
  return nlohmann::json::parse(Slurp(path), nullptr, false);
}

// Three 4 s sessions (small camera) and a broken bag, listed in sessions.yaml; made once.
class BatchTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(MakeTempDir("batch"));
    for (int seed = 1; seed <= 3; ++seed) {
      const auto sim = RunRoughlabel(
          "simulate --duration_s 4 --camera_width 256 --camera_height 136 --camera_fx 150 "
          "--camera_fy 150 --truth_label_rows 75 --seed " +
          std::to_string(seed) + " --out " + *dir_ + "/sim" + std::to_string(seed));
      ASSERT_EQ(sim.exit_code, 0) << sim.stderr_text;
    }
    std::ofstream(*dir_ + "/broken.bag") << "#ROSBAG V2.0\nthis is not a bag";
    std::ofstream yaml(*dir_ + "/sessions.yaml");
    yaml << "rig: sim1/rig_nominal.yaml\nsessions:\n"
            "  - {name: s3, bag: sim3/session.bag}\n"
            "  - {name: s1, bag: sim1/session.bag}\n"
            "  - {name: broken, bag: broken.bag}\n"
            "  - {name: s2, bag: sim2/session.bag, rig: sim2/rig_nominal.yaml}\n"
            "  - {name: s4, bag: not_driven.bag, skip: not driven}\n";
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Batch(const std::string& out, const std::string& flags = "") {
    return "batch --sessions " + *dir_ +
           "/sessions.yaml --calibrate=false --subimage_width 200 --subimage_height 100 "
           "--patches=false --out " +
           out + " " + flags;
  }
  static std::string* dir_;
};
std::string* BatchTest::dir_ = nullptr;

TEST_F(BatchTest, RecordsTheBrokenSessionFinishesTheOthersAndRerunsNothing) {
  const std::string out = *dir_ + "/one";
  const auto run = RunRoughlabel(Batch(out, "--jobs 2"));
  EXPECT_EQ(run.exit_code, 1) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("1 of 5 sessions failed (broken: "), std::string::npos)
      << run.stderr_text;
  const auto report = ReadJson(out + "/batch_report.json");
  ASSERT_TRUE(report.is_object());
  EXPECT_EQ(report["totals"]["ok"], 3);
  EXPECT_EQ(report["totals"]["failed"], 1);
  EXPECT_EQ(report["totals"]["skipped"], 1);
  ASSERT_EQ(report["sessions"].size(), 5u);
  EXPECT_EQ(report["sessions"][4]["status"], "skipped");
  EXPECT_EQ(report["sessions"][4]["reason"], "not driven");
  // Sorted by name; the broken one carries its reason.
  EXPECT_EQ(report["sessions"][0]["name"], "broken");
  EXPECT_EQ(report["sessions"][0]["status"], "failed");
  EXPECT_NE(report["sessions"][0]["reason"].get<std::string>().find("broken.bag"),
            std::string::npos);
  for (int i = 1; i <= 3; ++i) {
    EXPECT_EQ(report["sessions"][i]["status"], "ok") << report["sessions"][i]["reason"];
    EXPECT_GT(report["sessions"][i]["labeled_frames"].get<int>(), 10);
  }
  EXPECT_TRUE(io::FileExists(out + "/dataset/dataset.json"));
  EXPECT_TRUE(io::FileExists(out + "/s1/labels/manifest.json"));
  EXPECT_NE(Slurp(out + "/batch_report.md").find("**broken** (failed)"), std::string::npos);

  // A rerun of the finished batch reruns nothing and writes the same bytes.
  const auto before = Tree(out);
  const auto again = RunRoughlabel(Batch(out, "--jobs 2"));
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_EQ(again.stdout_text.find("  ran "), std::string::npos) << again.stdout_text;
  EXPECT_NE(again.stdout_text.find("cached"), std::string::npos) << again.stdout_text;
  EXPECT_TRUE(before == Tree(out));
}

TEST_F(BatchTest, ShardsAndMergeEqualOneRun) {
  const std::string one = *dir_ + "/single", sharded = *dir_ + "/sharded";
  ASSERT_EQ(RunRoughlabel(Batch(one)).exit_code, 1);
  const auto shard0 = RunRoughlabel(Batch(sharded, "--shard 0/2"));
  const auto shard1 = RunRoughlabel(Batch(sharded, "--shard 1/2"));
  // broken is first by name: shard 0 holds it.
  EXPECT_EQ(shard0.exit_code, 1) << shard0.stderr_text;
  EXPECT_EQ(shard1.exit_code, 0) << shard1.stderr_text;
  EXPECT_FALSE(io::FileExists(sharded + "/batch_report.json"));
  const auto merged = RunRoughlabel(Batch(sharded, "--merge"));
  EXPECT_EQ(merged.exit_code, 1) << merged.stderr_text;
  ExpectSameTrees(one, sharded);
  // A merge with other label flags than the shards' finds their labels stale.
  const auto stale = RunRoughlabel(Batch(sharded, "--merge --imu_window 20"));
  EXPECT_EQ(stale.exit_code, 1);
  EXPECT_NE(stale.stdout_text.find("s1 (its labels were not made from the current"),
            std::string::npos)
      << stale.stdout_text;
  ExpectSameTrees(one, sharded);  // and changes nothing
}

TEST_F(BatchTest, MergeNamesTheSessionsWithoutAResult) {
  const std::string out = *dir_ + "/partial";
  RunRoughlabel(Batch(out, "--shard 1/2"));
  const auto merged = RunRoughlabel(Batch(out, "--merge"));
  EXPECT_EQ(merged.exit_code, 1);
  EXPECT_NE(merged.stdout_text.find("without a result"), std::string::npos) << merged.stdout_text;
  EXPECT_NE(merged.stdout_text.find("broken"), std::string::npos);
  EXPECT_NE(merged.stderr_text.find("no result yet"), std::string::npos) << merged.stderr_text;
  EXPECT_FALSE(io::FileExists(out + "/dataset"));
}

TEST_F(BatchTest, KilledRunResumesToTheSameBytes) {
  const std::string clean = *dir_ + "/clean", killed = *dir_ + "/killed";
  ASSERT_EQ(RunRoughlabel(Batch(clean)).exit_code, 1);
  // SIGKILL at a few points of the run, then a run to the end.
  for (const char* when : {"0.3", "1.0", "2.0"}) {
    RunShell("timeout -s KILL " + std::string(when) + " '" + testing_util::RoughlabelBinary() +
             "' " + Batch(killed) + " > /dev/null 2>&1");
  }
  ASSERT_EQ(RunRoughlabel(Batch(killed)).exit_code, 1);
  const auto a = Tree(clean), b = Tree(killed);
  for (const auto& [rel, text] : a) {
    ASSERT_TRUE(b.count(rel)) << rel << " missing after the resumed run";
    EXPECT_TRUE(text == b.at(rel)) << rel << " differs after kill -9 + resume";
  }
  for (const auto& [rel, text] : b)
    EXPECT_TRUE(a.count(rel)) << rel << " only after kill -9 + resume";
}

TEST_F(BatchTest, AChangedLabelFlagRelabels) {
  const std::string out = *dir_ + "/relabel";
  ASSERT_EQ(RunRoughlabel(Batch(out)).exit_code, 1);
  const std::string labels = Slurp(out + "/s1/labels/labels_imu_value/000020.tiff");
  const auto changed = RunRoughlabel(Batch(out, "--imu_window 20"));
  EXPECT_EQ(changed.exit_code, 1);
  EXPECT_NE(changed.stdout_text.find("ran"), std::string::npos) << changed.stdout_text;
  EXPECT_NE(labels, Slurp(out + "/s1/labels/labels_imu_value/000020.tiff"));
  const auto manifest = ReadJson(out + "/s1/labels/manifest.json");
  EXPECT_EQ(manifest["flags"]["imu_window"], "20");
}

TEST_F(BatchTest, ADatasetThatCannotBeBuiltStillGetsTheReport) {
  const std::string out = *dir_ + "/crops";
  // The thesis's 726x300 sub-image does not fit the 256x136 camera.
  const auto run = RunRoughlabel(Batch(out, "--subimage_width 726 --subimage_height 300"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.stderr_text.find("726x300"), std::string::npos) << run.stderr_text;
  const auto report = ReadJson(out + "/batch_report.json");
  ASSERT_TRUE(report.is_object());
  EXPECT_EQ(report["totals"]["ok"], 3);
  EXPECT_NE(report["dataset_error"].get<std::string>().find("--subimage_width"), std::string::npos);
  EXPECT_NE(Slurp(out + "/batch_report.md").find("**Not built**"), std::string::npos);
}

TEST_F(BatchTest, RefusesBadFlags) {
  const std::string out = *dir_ + "/bad";
  for (const char* flags : {"--shard 2/2", "--shard x", "--jobs 0", "--bags '*.bag'",
                            "--merge --shard 0/2", "--imu_window -5"}) {
    const auto r = RunRoughlabel(Batch(out, flags));
    EXPECT_EQ(r.exit_code, 1) << flags;
    EXPECT_EQ(r.stderr_text.rfind("roughlabel batch: ", 0), 0u) << flags << ": " << r.stderr_text;
    EXPECT_FALSE(io::FileExists(out)) << flags;
  }
  const auto missing = RunRoughlabel("batch --sessions " + *dir_ + "/nope.yaml --out " + out);
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.stderr_text.find("nope.yaml"), std::string::npos) << missing.stderr_text;
}

}  // namespace
}  // namespace roughlabel

namespace roughlabel {
namespace {

// Four 10 s sessions that calibrate (they turn); the camera of `remounted` lags 120 ms
// instead of 30 ms. Calibration runs; the consistency check must single that one out.
TEST(BatchCalibration, CalibratesEverySessionAndFlagsTheRemountedOne) {
  const std::string dir = MakeTempDir("batch_calibration");
  const std::map<std::string, std::pair<int, double>> sessions = {
      {"a", {2, 0.03}}, {"b", {3, 0.03}}, {"c", {4, 0.03}}, {"remounted", {6, 0.12}}};
  std::ofstream yaml(dir + "/sessions.yaml");
  yaml << "rig: a/rig_nominal.yaml\nsessions:\n";
  for (const auto& [name, seed_offset] : sessions) {
    const auto sim = RunRoughlabel(
        "simulate --duration_s 10 --rest_s 0.5 --camera_width 512 --camera_height 272 "
        "--camera_fx 300 --camera_fy 300 --truth_label_rows 150 --truth_p2p_source heightmap "
        "--seed " +
        std::to_string(seed_offset.first) + " --time_offset_s " +
        std::to_string(seed_offset.second) + " --out " + dir + "/" + name);
    ASSERT_EQ(sim.exit_code, 0) << sim.stderr_text;
    yaml << "  - {name: " << name << ", bag: " << name << "/session.bag}\n";
  }
  yaml.close();
  const std::string batch = "batch --sessions " + dir + "/sessions.yaml --out " + dir +
                            "/out --jobs 2 --patches=false --subimage_width 400 "
                            "--subimage_height 200";
  const auto run = RunRoughlabel(batch);
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto report = ReadJson(dir + "/out/batch_report.json");
  ASSERT_TRUE(report.is_object());
  EXPECT_EQ(report["totals"]["ok"], 4);
  for (const auto& s : report["sessions"]) {
    ASSERT_TRUE(s["calibrated"].get<bool>()) << s["name"];
    EXPECT_EQ(s["calibration"]["verdict"], "usable") << s["name"];
    const double truth = sessions.at(s["name"].get<std::string>()).second;
    EXPECT_NEAR(s["calibration"]["time_offset_s"].get<double>(), truth, 0.002) << s["name"];
    // The orientation, comparable between rig files: the simulated camera looks 12 deg down.
    for (const auto& p : s["calibration"]["parameters"]) {
      if (p["name"] == "camera_pitch_rad") {
        EXPECT_NEAR(p["value"].get<double>(), 12.0 * M_PI / 180.0, 0.01) << s["name"];
      }
      if (p["name"] == "camera_roll_rad" || p["name"] == "camera_yaw_rad") {
        // Roll is the least determined (sigma 0.5 deg on these 10 s drives).
        EXPECT_NEAR(p["value"].get<double>(), 0.0, 0.03) << s["name"] << " " << p["name"];
      }
    }
  }
  ASSERT_EQ(report["flagged"].size(), 1u) << report["flagged"].dump();
  const std::string flagged = report["flagged"][0].get<std::string>();
  EXPECT_EQ(flagged.rfind("remounted: ", 0), 0u) << flagged;
  EXPECT_NE(flagged.find("time_offset_s"), std::string::npos) << flagged;
  EXPECT_NE(Slurp(dir + "/out/batch_report.md").find("**flagged**"), std::string::npos);
  EXPECT_TRUE(io::FileExists(dir + "/out/batch_report_calibration.png"));

  // A label flag changes: the labels are made again, the calibrations are not.
  const std::string calibration = Slurp(dir + "/out/a/calibration/C.yaml");
  const auto relabel = RunRoughlabel(batch + " --imu_window 20");
  ASSERT_EQ(relabel.exit_code, 0) << relabel.stderr_text;
  EXPECT_NE(relabel.stderr_text.find("calibration cached, frames cached, labels ran"),
            std::string::npos)
      << relabel.stderr_text;
  EXPECT_EQ(relabel.stderr_text.find("calibration ran"), std::string::npos);
  EXPECT_TRUE(calibration == Slurp(dir + "/out/a/calibration/C.yaml"));
}

}  // namespace
}  // namespace roughlabel
