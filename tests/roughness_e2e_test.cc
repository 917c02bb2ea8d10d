// End-to-end: `roughlabel roughness --input F --output G` (SPEC §9).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "roughlabel/io/cloud_io.h"
#include "roughlabel/io/files.h"
#include "roughlabel/pointcloud/roughness.h"
#include "tests/test_util.h"

namespace roughlabel {
namespace {

using testing_util::MakeTempDir;
using testing_util::RunRoughlabel;

// A bumpy 0.6 m square patch (spacing 0.04 m) and an apex 0.05 m above four corners.
std::vector<Eigen::Vector3d> TestCloud() {
  std::vector<Eigen::Vector3d> pts = {
      {10.09, 0.09, 0}, {9.91, 0.09, 0}, {10.09, -0.09, 0}, {9.91, -0.09, 0}, {10, 0, 0.05}};
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j)
      pts.emplace_back(0.04 * i, 0.04 * j, 0.01 * std::sin(1.3 * i) * std::cos(0.7 * j));
  return pts;
}

std::string WriteCloudText(const std::string& path, const std::vector<Eigen::Vector3d>& pts) {
  std::ofstream out(path);
  out << "// X Y Z intensity\n# written by the test\n";
  out.precision(17);
  for (const auto& p : pts) out << p.x() << " " << p.y() << " " << p.z() << " 42\n";
  return path;
}

std::vector<std::vector<std::string>> ReadRows(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::istringstream ss(line);
    std::vector<std::string> cols;
    for (std::string c; ss >> c;) cols.push_back(c);
    rows.push_back(cols);
  }
  return rows;
}

TEST(RoughnessE2eTest, AscInAscOutInInputOrderMatchesLibrary) {
  const std::string dir = MakeTempDir("rough");
  const auto pts = TestCloud();
  WriteCloudText(dir + "/in.xyz", pts);
  for (const std::string mode : {"abs", "max", "mean"}) {
    const auto r = RunRoughlabel("roughness --input " + dir + "/in.xyz --output " + dir +
                                 "/out.asc --mode " + mode + " --threads 2");
    ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
    const auto rows = ReadRows(dir + "/out.asc");
    ASSERT_EQ(rows.size(), pts.size());
    pointcloud::RoughnessOptions o;
    o.mode = pointcloud::ParseP2PMode(mode).value();
    const std::vector<double> want = pointcloud::ComputeRoughness(pts, o);
    int nan_rows = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
      ASSERT_EQ(rows[i].size(), 4u);
      EXPECT_EQ(std::stod(rows[i][0]), pts[i].x()) << "row " << i << " out of order";
      EXPECT_EQ(std::stod(rows[i][2]), pts[i].z());
      if (std::isnan(want[i])) {
        EXPECT_EQ(rows[i][3], "nan");
        ++nan_rows;
      } else {
        EXPECT_NEAR(std::stod(rows[i][3]), want[i], 1e-12) << mode << " row " << i;
      }
    }
    EXPECT_LT(nan_rows, 10);
    if (std::string(mode) == "abs") {
      EXPECT_NEAR(std::stod(rows[4][3]), 0.05, 1e-12);  // the apex over its four corners
    }
  }
}

TEST(RoughnessE2eTest, PcdOutputAndPlyInput) {
  const std::string dir = MakeTempDir("rough");
  const auto pts = TestCloud();
  {
    std::ofstream ply(dir + "/in.ply");
    ply << "ply\nformat ascii 1.0\nelement vertex " << pts.size()
        << "\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
    ply.precision(17);
    for (const auto& p : pts) ply << p.x() << " " << p.y() << " " << p.z() << "\n";
  }
  const auto r = RunRoughlabel("roughness --input " + dir + "/in.ply --output " + dir +
                               "/out.pcd --radius 0.15 --include_query");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto text = io::ReadFile(dir + "/out.pcd");
  ASSERT_TRUE(text.ok());
  EXPECT_NE(text->find("FIELDS x y z roughness"), std::string::npos);
  const auto back = io::ReadPointCloud(dir + "/out.pcd");
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->size(), pts.size());
  EXPECT_EQ((*back)[7], pts[7]);
}

TEST(RoughnessE2eTest, BadInputsExitOneWithAReasonAndNoOutput) {
  const std::string dir = MakeTempDir("rough");
  WriteCloudText(dir + "/in.xyz", TestCloud());
  struct Case {
    std::string args, expect;
  };
  std::ofstream(dir + "/bad.txt") << "1 2 3\n# fine\n4 five 6\n";
  const std::vector<Case> cases = {
      {"--input " + dir + "/missing.xyz", "does not exist"},
      {"--input " + dir + "/bad.txt", "bad.txt:3"},
      {"--input " + dir + "/in.las", "extension"},
      {"--input " + dir + "/in.xyz --radius 0", "radius"},
      {"--input " + dir + "/in.xyz --radius -0.2", "radius"},
      {"--input " + dir + "/in.xyz --mode median", "abs, max or mean"},
      {"--output " + dir + "/out.asc", "--input"},
  };
  for (const Case& c : cases) {
    std::string args = "roughness " + c.args;
    if (c.args.find("--output") == std::string::npos) args += " --output " + dir + "/out.asc";
    const auto r = RunRoughlabel(args);
    EXPECT_EQ(r.exit_code, 1) << args;
    EXPECT_NE(r.stderr_text.find("roughlabel roughness: "), std::string::npos) << r.stderr_text;
    EXPECT_NE(r.stderr_text.find(c.expect), std::string::npos) << args << "\n" << r.stderr_text;
    EXPECT_FALSE(io::FileExists(dir + "/out.asc")) << args;
  }
  const auto r = RunRoughlabel("roughness --input " + dir + "/in.xyz --output " + dir + "/o.las");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_FALSE(io::FileExists(dir + "/o.las"));
}

TEST(RoughnessE2eTest, OutputEqualToTheInputIsRefusedAndTheInputKept) {
  const std::string dir = MakeTempDir("same");
  WriteCloudText(dir + "/in.xyz", TestCloud());
  std::filesystem::create_symlink(dir + "/in.xyz", dir + "/link.xyz");
  const std::string before = io::FileChecksum(dir + "/in.xyz").value();
  for (const char* out : {"/in.xyz", "/./in.xyz", "/link.xyz"}) {
    const auto r = RunRoughlabel("roughness --input " + dir + "/in.xyz --output " + dir + out);
    EXPECT_EQ(r.exit_code, 1) << out;
    EXPECT_NE(r.stderr_text.find("is the input --input"), std::string::npos) << r.stderr_text;
  }
  EXPECT_EQ(io::FileChecksum(dir + "/in.xyz").value(), before);
  // An output in a folder that is a file: a clean error before the computation.
  const auto r =
      RunRoughlabel("roughness --input " + dir + "/in.xyz --output " + dir + "/in.xyz/out.asc");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("is not a directory"), std::string::npos) << r.stderr_text;
}

}  // namespace
}  // namespace roughlabel
