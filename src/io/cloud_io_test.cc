// Cloud files for `roughlabel roughness`: text parsing rules, PCD/PLY reading, round trips.
#include "roughlabel/io/cloud_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "roughlabel/io/files.h"
#include "tests/test_util.h"

namespace roughlabel::io {
namespace {

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST(CloudIoTest, ParsesColumnsCommentsAndExtraColumns) {
  const auto pts = ParseXyzText(
      "// X Y Z R G B\n# comment\n\n1 2 3\n  4.5\t-5e-1  6 255 0 0\r\n7,8,9\n1e3 2 3 extra\n",
      "t.asc");
  ASSERT_TRUE(pts.ok()) << pts.status().message();
  ASSERT_EQ(pts->size(), 4u);
  EXPECT_EQ((*pts)[0], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ((*pts)[1], Eigen::Vector3d(4.5, -0.5, 6));
  EXPECT_EQ((*pts)[2], Eigen::Vector3d(7, 8, 9));
  EXPECT_EQ((*pts)[3], Eigen::Vector3d(1000, 2, 3));
}

TEST(CloudIoTest, BadLineNamesFileAndLine) {
  const auto pts = ParseXyzText("1 2 3\n# ok\n4 5\n", "cloud.xyz");
  ASSERT_FALSE(pts.ok());
  EXPECT_NE(pts.status().message().find("cloud.xyz:3"), std::string::npos)
      << pts.status().message();
  EXPECT_FALSE(ParseXyzText("1 2 3x\n", "c.xyz").ok());
  EXPECT_FALSE(ParseXyzText("a b c\n", "c.xyz").ok());
}

TEST(CloudIoTest, UnknownExtensionAndMissingFile) {
  const std::string dir = testing_util::MakeTempDir("cloud");
  auto r = ReadPointCloud(dir + "/a.las");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find(".las"), std::string::npos);
  r = ReadPointCloud(dir + "/missing.xyz");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("does not exist"), std::string::npos);
}

TEST(CloudIoTest, AscRoundTripIsExactAndKeepsNaN) {
  const std::string dir = testing_util::MakeTempDir("cloud");
  const std::vector<Eigen::Vector3d> pts = {{0.1, -2.0 / 3.0, 1e-9}, {1234.5678901234, 0, 7}};
  const std::vector<double> values = {0.0123456789012345, std::nan("")};
  ASSERT_TRUE(WriteRoughnessCloud(dir + "/out.asc", pts, values).ok());
  auto text = ReadFile(dir + "/out.asc");
  ASSERT_TRUE(text.ok());
  EXPECT_NE(text->find(" nan\n"), std::string::npos);
  auto back = ReadPointCloud(dir + "/out.asc");
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->size(), 2u);
  EXPECT_EQ((*back)[0], pts[0]);  // shortest round-trip numbers: bit-exact
  EXPECT_EQ((*back)[1], pts[1]);
}

TEST(CloudIoTest, PcdOutputReadsBackWithPcl) {
  const std::string dir = testing_util::MakeTempDir("cloud");
  const std::vector<Eigen::Vector3d> pts = {{0.5, 1.5, 2.5}, {-1, 0.25, 3}};
  ASSERT_TRUE(WriteRoughnessCloud(dir + "/out.pcd", pts, {0.01, std::nan("")}).ok());
  auto text = ReadFile(dir + "/out.pcd");
  ASSERT_TRUE(text.ok());
  EXPECT_NE(text->find("FIELDS x y z roughness"), std::string::npos);
  auto back = ReadPointCloud(dir + "/out.pcd");
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->size(), 2u);
  EXPECT_EQ((*back)[1], pts[1]);
}

TEST(CloudIoTest, ReadsPcdFloatAndAsciiPly) {
  const std::string dir = testing_util::MakeTempDir("cloud");
  WriteText(dir + "/a.pcd",
            "VERSION .7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
            "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
            "1 2 3 9\n0.5 0.25 -4 9\n");
  auto pcd = ReadPointCloud(dir + "/a.pcd");
  ASSERT_TRUE(pcd.ok()) << pcd.status().message();
  ASSERT_EQ(pcd->size(), 2u);
  EXPECT_EQ((*pcd)[1], Eigen::Vector3d(0.5, 0.25, -4));
  WriteText(dir + "/b.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nend_header\n1 2 3\n4 5 6\n-1 -2 0.5\n");
  auto ply = ReadPointCloud(dir + "/b.ply");
  ASSERT_TRUE(ply.ok()) << ply.status().message();
  ASSERT_EQ(ply->size(), 3u);
  EXPECT_EQ((*ply)[2], Eigen::Vector3d(-1, -2, 0.5));
  WriteText(dir + "/bad.pcd", "not a pcd\n");
  EXPECT_FALSE(ReadPointCloud(dir + "/bad.pcd").ok());
  WriteText(dir + "/bad.ply", "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n");
  EXPECT_FALSE(ReadPointCloud(dir + "/bad.ply").ok());
  WriteText(dir + "/junk.ply", "junk\n");
  EXPECT_FALSE(ReadPointCloud(dir + "/junk.ply").ok());
}

TEST(CloudIoTest, RejectsUnknownOutputExtension) {
  const std::string dir = testing_util::MakeTempDir("cloud");
  EXPECT_FALSE(WriteRoughnessCloud(dir + "/out.las", {{0, 0, 0}}, {0.0}).ok());
  EXPECT_FALSE(FileExists(dir + "/out.las"));
}

TEST(CloudIoTest, HeadersClaimingMorePointsThanTheFileHoldsAreRefused) {
  const std::string dir = testing_util::MakeTempDir("cloud");
  const std::string pcd_header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
      "WIDTH 4000000000\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4000000000\n";
  for (const std::string data : {"binary", "ascii"}) {
    WriteText(dir + "/huge.pcd", pcd_header + "DATA " + data + "\n0 0 0\n");
    const auto pcd = ReadPointCloud(dir + "/huge.pcd");
    ASSERT_FALSE(pcd.ok());
    EXPECT_NE(pcd.status().message().find("the header claims"), std::string::npos)
        << data << ": " << pcd.status().message();
  }
  // 1000000 points x 12 bytes = 12000000 (0x00B71B00) bytes from 8 compressed bytes.
  WriteText(dir + "/zip.pcd",
            "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1000000\n"
            "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1000000\nDATA binary_compressed\n" +
                std::string("\x08\0\0\0\x00\x1b\xb7\x00", 8) + "12345678");
  const auto zip = ReadPointCloud(dir + "/zip.pcd");
  ASSERT_FALSE(zip.ok());
  EXPECT_NE(zip.status().message().find("8 compressed bytes cannot unpack to 12000000"),
            std::string::npos)
      << zip.status().message();
  WriteText(dir + "/huge.ply",
            "ply\nformat binary_little_endian 1.0\nelement vertex 3000000000\nproperty float x\n"
            "property float y\nproperty float z\nend_header\n0000");
  const auto ply = ReadPointCloud(dir + "/huge.ply");
  ASSERT_FALSE(ply.ok());
  EXPECT_NE(ply.status().message().find("the header claims 36000000000 bytes"), std::string::npos)
      << ply.status().message();
}

TEST(CloudIoTest, DirectoriesEmptyCloudsAndNonFiniteTextAreErrors) {
  const std::string dir = testing_util::MakeTempDir("cloud") + "/cloud_dir.xyz";
  std::filesystem::create_directories(dir);
  const auto directory = ReadPointCloud(dir);
  ASSERT_FALSE(directory.ok());
  EXPECT_NE(directory.status().message().find("not a regular file"), std::string::npos)
      << directory.status().message();
  const std::string empty = testing_util::MakeTempDir("cloud") + "/empty.xyz";
  WriteText(empty, "# only a comment\n");
  const auto none = ReadPointCloud(empty);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("has no points"), std::string::npos)
      << none.status().message();
  const auto nan = ParseXyzText("1 2 3\nnan 0 0\n", "c.xyz");
  ASSERT_FALSE(nan.ok());
  EXPECT_NE(nan.status().message().find("c.xyz:2"), std::string::npos);
  EXPECT_FALSE(ParseXyzText("1 2 inf\n", "c.xyz").ok());
}

}  // namespace
}  // namespace roughlabel::io
