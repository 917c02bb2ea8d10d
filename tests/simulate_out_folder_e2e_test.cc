// `roughlabel simulate --out DIR` and its folder (docs/decisions.md, "Reliability: output
// folders"): a full disk is an error that leaves DIR as it was; an earlier session is replaced
// only with --overwrite, and then only its own files; other files in DIR are kept.
#include <gtest/gtest.h>

#include <filesystem>

#include "roughlabel/io/files.h"
#include "tests/test_util.h"

namespace roughlabel {
namespace {

namespace fs = std::filesystem;
using testing_util::MakeTempDir;
using testing_util::RunRoughlabel;

constexpr char kSim[] =
    "simulate --duration_s 3 --camera_width 256 --camera_height 136 --camera_fx 150 "
    "--camera_fy 150 --out ";

int CountFiles(const std::string& dir) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

TEST(SimulateOutFolder, FullDiskIsAnErrorAndLeavesTheFolderAsItWas) {
  const std::string dir = MakeTempDir("full");
  ASSERT_TRUE(fs::create_directories(dir + "/mine"));
  ASSERT_TRUE(io::WriteFileAtomic(dir + "/mine/notes.txt", "x").ok());
  // A 1 MB file-size limit with SIGXFSZ ignored: writes fail with EFBIG, like a full disk.
  for (const std::string& out : {dir + "/new", dir + "/mine"}) {
    const auto r = testing_util::RunShell("trap '' XFSZ; ulimit -f 2048; " +
                                          testing_util::RoughlabelBinary() + " " + kSim + out);
    EXPECT_EQ(r.exit_code, 1) << r.stderr_text;
    EXPECT_NE(r.stderr_text.find("roughlabel simulate: "), std::string::npos) << r.stderr_text;
    EXPECT_NE(r.stderr_text.find("disk full?"), std::string::npos) << r.stderr_text;
    EXPECT_NE(r.stderr_text.find(out + "/session.bag"), std::string::npos) << r.stderr_text;
    EXPECT_EQ(r.stderr_text.find(".simulate.tmp"), std::string::npos) << r.stderr_text;
  }
  EXPECT_FALSE(fs::exists(dir + "/new"));
  EXPECT_EQ(CountFiles(dir + "/mine"), 1);
  EXPECT_EQ(fs::directory_iterator(dir + "/mine")->path().filename(), "notes.txt");
}

TEST(SimulateOutFolder, AnEarlierSessionIsReplacedOnlyWithOverwriteAndOnlyItsFiles) {
  const std::string out = MakeTempDir("again");
  ASSERT_TRUE(io::WriteFileAtomic(out + "/notes.txt", "mine").ok());
  ASSERT_EQ(RunRoughlabel(kSim + out).exit_code, 0);
  EXPECT_EQ(io::ReadFile(out + "/notes.txt").value(), "mine");
  ASSERT_TRUE(io::WriteFileAtomic(out + "/truth/mine.txt", "mine too").ok());  // truth/ exists
  const std::string bag = io::FileChecksum(out + "/session.bag").value();
  auto r = RunRoughlabel(kSim + out + " --seed 2");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("holds a simulated session"), std::string::npos) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("--overwrite"), std::string::npos) << r.stderr_text;
  EXPECT_EQ(io::FileChecksum(out + "/session.bag").value(), bag);
  const size_t truth_frames = io::ListFiles(out + "/truth/terrain_p2p_class", ".png")->size();
  // A shorter session replaces the earlier one: no truth frame of the old one stays.
  r = RunRoughlabel(std::string(kSim) + out + " --seed 2 --duration_s 2 --overwrite");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(io::FileChecksum(out + "/session.bag").value(), bag);
  EXPECT_LT(io::ListFiles(out + "/truth/terrain_p2p_class", ".png")->size(), truth_frames);
  EXPECT_EQ(io::ReadFile(out + "/notes.txt").value(), "mine");
  EXPECT_EQ(io::ReadFile(out + "/truth/mine.txt").value(), "mine too");
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_EQ(e.path().filename().string().find(".simulate.tmp"), std::string::npos);
  }
}

}  // namespace
}  // namespace roughlabel
