// `roughlabel calibrate --out`: an output that is an input (the rig, the bag) is refused before
// any work, and the input is kept (docs/decisions.md, "Reliability: output folders").
#include <gtest/gtest.h>

#include "roughlabel/io/files.h"
#include "tests/test_util.h"

namespace roughlabel {
namespace {

TEST(CalibrateOut, OutputThatIsAnInputIsRefused) {
  const std::string dir = testing_util::MakeTempDir("calib_out");
  const std::string rig = dir + "/rig.yaml",
                    bag = testing_util::TestDataPath("jackal_imu_odom.bag");
  ASSERT_TRUE(io::WriteFileAtomic(rig, "path_height_m: 2.0\n").ok());
  const std::string base = "calibrate --bag " + bag + " --rig " + rig;
  for (const std::string& extra :
       {" --out " + rig, " --out " + dir + "/c.yaml --calib_trajectory_out " + rig}) {
    const auto r = testing_util::RunRoughlabel(base + extra);
    EXPECT_EQ(r.exit_code, 1) << extra;
    EXPECT_NE(r.stderr_text.find("is the input --rig"), std::string::npos) << r.stderr_text;
    EXPECT_EQ(io::ReadFile(rig).value(), "path_height_m: 2.0\n");
  }
  const auto r = testing_util::RunRoughlabel(base + " --out " + bag);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("is the input --bag"), std::string::npos) << r.stderr_text;
}

}  // namespace
}  // namespace roughlabel
