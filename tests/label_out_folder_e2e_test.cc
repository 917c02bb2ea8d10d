// End-to-end tests of `roughlabel label --out` reuse (docs/decisions.md, "Reliability: output
// folders"): a resume after kill -9 (with and without --p2p) gives the clean run's bytes;
// another bag, rig or flags are refused with the reason and nothing changes; --overwrite
// replaces only the tool's own files; a foreign folder is refused; nothing is written when
// the inputs fail; the output may not be an input; a read-only folder fails before work.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "roughlabel/io/files.h"
#include "tests/test_util.h"

namespace roughlabel {
namespace {

namespace fs = std::filesystem;
using testing_util::MakeTempDir;
using testing_util::RunRoughlabel;

// A small simulated session (with depth, for --p2p), made once for the suite.
class LabelOutFolder : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(MakeTempDir("session"));
    ASSERT_EQ(RunRoughlabel(Simulate() + *dir_ + "/a").exit_code, 0);
  }
  static std::string Simulate() {
    return "simulate --duration_s 4 --camera_width 256 --camera_height 136 --camera_fx 150 "
           "--camera_fy 150 --truth_label_rows 75 --out ";
  }
  // The second session (another seed), made by the tests that need it.
  static void MakeSessionB() {
    if (!io::FileExists(*dir_ + "/b/session.bag")) {
      ASSERT_EQ(RunRoughlabel(Simulate() + *dir_ + "/b --seed 2").exit_code, 0);
    }
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Bag(const char* which = "a") { return *dir_ + "/" + which + "/session.bag"; }
  static std::string Rig(const char* which = "a") {
    return *dir_ + "/" + which + "/truth/rig.yaml";
  }
  static std::string Label(const std::string& out, const std::string& extra = "",
                           const char* bag = "a") {
    return "label --bag " + Bag(bag) + " --rig " + Rig() +
           " --start_width_px 181 --max_label_rows 75 --progress=false --out " + out + " " + extra;
  }
  static std::string* dir_;
};
std::string* LabelOutFolder::dir_ = nullptr;

// Relative path -> checksum of every file under `dir`.
std::map<std::string, std::string> Checksums(const std::string& dir) {
  std::map<std::string, std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    out[fs::relative(e.path(), dir).string()] = io::FileChecksum(e.path().string()).value();
  }
  return out;
}

// What a kill -9 in the middle of the frames leaves: the incomplete manifest, frames missing
// some of their files, no (here: a truncated) frames.csv, a temporary file of a dead process.
void LikeAKill(const std::string& out, bool p2p) {
  auto manifest = nlohmann::ordered_json::parse(io::ReadFile(out + "/manifest.json").value());
  nlohmann::ordered_json incomplete;
  for (const char* key : {"tool", "version"}) incomplete[key] = manifest[key];
  incomplete["complete"] = false;
  incomplete["run_identity"] = manifest["run_identity"];
  ASSERT_TRUE(io::WriteFileAtomic(out + "/manifest.json", incomplete.dump(2) + "\n").ok());
  const std::string frames = io::ReadFile(out + "/frames.csv").value();
  ASSERT_TRUE(io::WriteFileAtomic(out + "/frames.csv", frames.substr(0, frames.size() / 3)).ok());
  for (const std::string f : {"/images/000012.png", "/labels_imu/000013.png",
                              "/overlays/000014.jpg", "/velocity_mask/000015.tiff"}) {
    ASSERT_TRUE(fs::remove(out + f)) << f;
  }
  if (p2p) {
    ASSERT_TRUE(fs::remove(out + "/labels_p2p/000016.png"));
  }
  fs::remove_all(out + "/plots");
  fs::copy_file(out + "/images/000011.png", out + "/images/000020.tmp999999.png");
}

TEST_F(LabelOutFolder, ResumeAfterAKillIsByteIdenticalWithAndWithoutP2P) {
  for (const bool p2p : {false, true}) {
    const std::string out = MakeTempDir(p2p ? "p2p" : "imu") + "/labels";
    const std::string args = Label(out, p2p ? "--p2p" : "");
    ASSERT_EQ(RunRoughlabel(args).exit_code, 0);
    const auto clean = Checksums(out);
    ASSERT_GT(clean.size(), 100u);
    // A plain rerun skips everything and changes nothing.
    auto again = RunRoughlabel(args);
    ASSERT_EQ(again.exit_code, 0) << again.stderr_text;
    EXPECT_EQ(Checksums(out), clean);
    LikeAKill(out, p2p);
    again = RunRoughlabel(args);
    ASSERT_EQ(again.exit_code, 0) << again.stderr_text;
    EXPECT_NE(again.stdout_text.find("already done"), std::string::npos);
    EXPECT_EQ(Checksums(out), clean) << "p2p " << p2p;
  }
}

TEST_F(LabelOutFolder, AnotherBagRigOrFlagsIsRefusedAndNothingChanges) {
  MakeSessionB();
  const std::string out = MakeTempDir("refuse") + "/labels";
  ASSERT_EQ(RunRoughlabel(Label(out)).exit_code, 0);
  const auto before = Checksums(out);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {Label(out, "", "b"), "was made from bag " + Bag()},
      {Label(out, "--imu_window 30"), "was made with --imu_window=0, this run has --imu_window=30"},
      {Label(out, "--p2p"), "--p2p=false, this run has --p2p=true"},
      {"label --bag " + Bag() + " --rig " + *dir_ +
           "/a/rig_nominal.yaml --start_width_px 181 "
           "--max_label_rows 75 --out " +
           out,
       "was made with rig " + Rig()},
  };
  for (const auto& [args, reason] : cases) {
    const auto r = RunRoughlabel(args);
    EXPECT_EQ(r.exit_code, 1) << args;
    EXPECT_NE(r.stderr_text.find(reason), std::string::npos) << r.stderr_text;
    EXPECT_NE(r.stderr_text.find("--overwrite"), std::string::npos) << r.stderr_text;
    EXPECT_EQ(Checksums(out), before) << args;
  }
  // A refusal threshold changes no output byte: the same run, resumed.
  const auto r = RunRoughlabel(Label(out, "--min_labeled_fraction 0.5"));
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(r.stdout_text.find("already done"), std::string::npos) << r.stdout_text;
}

TEST_F(LabelOutFolder, OverwriteReplacesOnlyTheToolsOwnFiles) {
  MakeSessionB();
  const std::string out = MakeTempDir("overwrite") + "/labels";
  ASSERT_EQ(RunRoughlabel(Label(out, "--p2p")).exit_code, 0);
  ASSERT_TRUE(io::WriteFileAtomic(out + "/notes.txt", "mine").ok());
  ASSERT_TRUE(io::WriteFileAtomic(out + "/images/keep.png", "mine too").ok());
  ASSERT_TRUE(io::WriteFileAtomic(out + "/labels_p2p/readme.md", "and mine").ok());
  const auto r = RunRoughlabel(Label(out, "--max_frames 5 --overwrite", "b"));
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_EQ(io::ReadFile(out + "/notes.txt").value(), "mine");
  EXPECT_EQ(io::ReadFile(out + "/images/keep.png").value(), "mine too");
  EXPECT_EQ(io::ReadFile(out + "/labels_p2p/readme.md").value(), "and mine");
  // The earlier run's frames are gone: only the new run's five frames (and the user's file).
  EXPECT_EQ(io::ListFiles(out + "/images", ".png").value().size(), 6u);
  EXPECT_FALSE(fs::exists(out + "/labels_p2p/000000.png"));
  // The same bytes as a clean run with these flags into a fresh folder (overwrite not recorded).
  const std::string clean = MakeTempDir("overwrite_clean") + "/labels";
  ASSERT_EQ(RunRoughlabel(Label(clean, "--max_frames 5", "b")).exit_code, 0);
  EXPECT_EQ(io::ReadFile(out + "/frames.csv").value(), io::ReadFile(clean + "/frames.csv").value());
  auto replaced = Checksums(out), fresh = Checksums(clean);
  for (const char* mine : {"notes.txt", "images/keep.png", "labels_p2p/readme.md"}) {
    replaced.erase(mine);
  }
  replaced.erase("manifest.json");  // names its own --out
  fresh.erase("manifest.json");
  EXPECT_EQ(replaced, fresh);
}

TEST_F(LabelOutFolder, FolderWithoutAManifestIsRefused) {
  // Someone's files: refused with or without --overwrite, untouched.
  const std::string mine = MakeTempDir("foreign");
  ASSERT_TRUE(io::WriteFileAtomic(mine + "/thesis.pdf", "pdf").ok());
  for (const std::string extra : {"", "--overwrite"}) {
    const auto r = RunRoughlabel(Label(mine, extra));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.stderr_text.find("is not a `roughlabel label` folder"), std::string::npos)
        << r.stderr_text;
    EXPECT_NE(r.stderr_text.find("thesis.pdf"), std::string::npos) << r.stderr_text;
    EXPECT_EQ(Checksums(mine).size(), 1u);
    EXPECT_FALSE(fs::exists(mine + "/images"));
  }
  // Only label outputs but no manifest: unknown origin, replaced only with --overwrite.
  const std::string orphan = MakeTempDir("orphan");
  ASSERT_TRUE(fs::create_directories(orphan + "/images"));
  ASSERT_TRUE(io::WriteFileAtomic(orphan + "/images/000003.png", "old").ok());
  auto r = RunRoughlabel(Label(orphan));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("but no manifest.json"), std::string::npos) << r.stderr_text;
  EXPECT_EQ(io::ReadFile(orphan + "/images/000003.png").value(), "old");
  r = RunRoughlabel(Label(orphan, "--overwrite"));
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(io::ReadFile(orphan + "/images/000003.png").value(), "old");
}

TEST_F(LabelOutFolder, FailingInputsWriteNothing) {
  const std::string dir = MakeTempDir("fail");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {Label(dir + "/o1", "--topic_image /nope"), "/nope"},
      {Label(dir + "/o2", "--p2p --topic_depth /nope"), "/nope"},
      // A bag without images (the real Jackal bag): refused before path.csv and the plots.
      {"label --bag " + testing_util::TestDataPath("jackal_imu_odom.bag") + " --rig " + Rig() +
           " --topic_odom /jackal_velocity_controller/odom --out " + dir + "/o3",
       "/camera/left/image_rect_color"},
  };
  for (const auto& [args, reason] : cases) {
    const auto r = RunRoughlabel(args);
    EXPECT_EQ(r.exit_code, 1) << args;
    EXPECT_NE(r.stderr_text.find(reason), std::string::npos) << r.stderr_text;
  }
  EXPECT_TRUE(Checksums(dir).empty());
  EXPECT_FALSE(fs::exists(dir + "/o1"));
  // Into an existing run's folder: the folder is left as it was.
  const std::string out = dir + "/run";
  ASSERT_EQ(RunRoughlabel(Label(out)).exit_code, 0);
  const auto before = Checksums(out);
  EXPECT_EQ(RunRoughlabel(Label(out, "--topic_image /nope --overwrite")).exit_code, 1);
  EXPECT_EQ(Checksums(out), before);
}

TEST_F(LabelOutFolder, OutputMayNotBeAnInput) {
  const std::string dir = MakeTempDir("input");
  const std::string copy = dir + "/drive.bag";
  fs::copy_file(Bag(), copy);
  const std::string rig = " --rig " + Rig() + " --out ";
  for (const std::string& out : {copy, copy + "/labels"}) {
    const auto r = RunRoughlabel("label --bag " + copy + rig + out);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.stderr_text.find("the input --bag"), std::string::npos) << r.stderr_text;
  }
  // A trajectory that is the folder's own path.csv would be overwritten by the run.
  ASSERT_TRUE(fs::create_directories(dir + "/out"));
  ASSERT_TRUE(fs::copy_file(*dir_ + "/a/truth/trajectory.csv", dir + "/out/path.csv"));
  const auto r = RunRoughlabel(Label(dir + "/out", "--trajectory " + dir + "/out/path.csv"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("contains the input --trajectory"), std::string::npos)
      << r.stderr_text;
  EXPECT_FALSE(fs::exists(dir + "/out/images"));
  EXPECT_EQ(io::FileChecksum(copy).value(), io::FileChecksum(Bag()).value());
}

TEST_F(LabelOutFolder, ReadOnlyFolderFailsBeforeWork) {
  const std::string dir = MakeTempDir("readonly");
  if (geteuid() == 0) {
    // Permission bits do not stop root: a read-only mount does.
    if (testing_util::RunShell("mount -t tmpfs -o ro,size=64k tmpfs " + dir).exit_code != 0) {
      GTEST_SKIP() << "root without a read-only folder to test";
    }
  } else {
    fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
  }
  const auto r = RunRoughlabel(Label(dir + "/labels"));
  if (geteuid() == 0) testing_util::RunShell("umount " + dir);
  fs::permissions(dir, fs::perms::owner_all);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("cannot write in " + dir), std::string::npos) << r.stderr_text;
}

}  // namespace
}  // namespace roughlabel
