// The README's main job, at quarter resolution: simulate, calibrate, label three ways, compare.
#include <gtest/gtest.h>

#include "roughlabel/io/files.h"
#include "tests/test_util.h"

namespace roughlabel {
namespace {

TEST(Demo, RunsTheWholeChainAndReportsEachLabelSet) {
  const std::string dir = testing_util::MakeTempDir("demo");
  const auto result =
      testing_util::RunRoughlabel("demo --demo_quick --demo_duration_s 9 --out " + dir);
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const std::string& report = result.stdout_text;
  EXPECT_NE(report.find("nominal rig"), std::string::npos) << report;
  EXPECT_NE(report.find("true rig + trajectory"), std::string::npos);
  // The truth-rig labels agree with themselves; the nominal rig's do not, entirely.
  EXPECT_NE(report.find("100.00 %"), std::string::npos) << report;
  EXPECT_NE(report.find("calibration"), std::string::npos);
  // The quick demo's calibration is refused (too few tracked features at 256 x 136): the
  // metric footprint row of the true rig is there either way.
  EXPECT_NE(report.find("true rig, metric footprint"), std::string::npos) << report;
  // The felt precision table, from the labels' times.
  EXPECT_NE(report.find("felt precision (%"), std::string::npos) << report;
  EXPECT_TRUE(io::FileExists(dir + "/labels_truth/labels_time"));
  EXPECT_TRUE(io::FileExists(dir + "/report.txt"));
  EXPECT_TRUE(io::FileExists(dir + "/labels_nominal/overlays"));
  EXPECT_TRUE(io::FileExists(dir + "/session/truth/rig.yaml"));
  auto nominal = io::ListFiles(dir + "/labels_nominal/labels_imu", ".png");
  ASSERT_TRUE(nominal.ok());
  EXPECT_GT(nominal->size(), 50u);

  // Again into the same folder: refused (its session.bag and labels are kept) unless
  // --overwrite, which replaces the demo's files and keeps the user's.
  ASSERT_TRUE(io::WriteFileAtomic(dir + "/notes.txt", "mine").ok());
  ASSERT_TRUE(io::WriteFileAtomic(dir + "/session/my.bag", "my bag").ok());
  const std::string bag = io::FileChecksum(dir + "/session/session.bag").value();
  auto again = testing_util::RunRoughlabel(
      "demo --demo_quick --demo_duration_s 9 --seed 2 "
      "--demo_calibrate=false --out " +
      dir);
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.stderr_text.find("holds an earlier demo"), std::string::npos)
      << again.stderr_text;
  EXPECT_EQ(io::FileChecksum(dir + "/session/session.bag").value(), bag);
  again = testing_util::RunRoughlabel(
      "demo --demo_quick --demo_duration_s 9 --seed 2 "
      "--demo_calibrate=false --overwrite --out " +
      dir);
  ASSERT_EQ(again.exit_code, 0) << again.stderr_text;
  EXPECT_NE(io::FileChecksum(dir + "/session/session.bag").value(), bag);
  EXPECT_EQ(io::ReadFile(dir + "/notes.txt").value(), "mine");
  EXPECT_EQ(io::ReadFile(dir + "/session/my.bag").value(), "my bag");
  EXPECT_FALSE(io::FileExists(dir + "/labels_calibrated"));  // not run this time
}

}  // namespace
}  // namespace roughlabel
