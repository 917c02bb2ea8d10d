#include "roughlabel/io/files.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace roughlabel::io {
namespace {
namespace fs = std::filesystem;

std::string TempDir() {
  const fs::path dir =
      fs::temp_directory_path() / ("roughlabel_files_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir.string();
}

TEST(Files, TrajectoryCsvRoundTripsExactly) {
  Path path = {{0.0, 0.0, 0.0, 0.0}, {0.005, 0.1 / 3.0, -1e-9, 0.1234567890123}};
  const std::string file = TempDir() + "/path.csv";
  ASSERT_TRUE(WriteTrajectoryCsv(file, path).ok());
  auto back = ReadTrajectoryCsv(file);
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->size(), 2u);
  EXPECT_EQ((*back)[1].x_m, 0.1 / 3.0);  // 17 significant digits: exact
  EXPECT_EQ((*back)[1].theta_rad, 0.1234567890123);
}

TEST(Files, BadTrajectoryCsvNamesTheLine) {
  const std::string file = TempDir() + "/bad.csv";
  std::ofstream(file) << "t,x,y,theta\n0,0,0,0\n0.1,1,2\n";
  auto bad = ReadTrajectoryCsv(file);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("bad.csv:3"), std::string::npos) << bad.status().message();
  std::ofstream(file) << "0,0,0,0\n0,1,2,3\n";
  auto repeated = ReadTrajectoryCsv(file);
  ASSERT_FALSE(repeated.ok());
  EXPECT_NE(repeated.status().message().find("must increase"), std::string::npos);
  EXPECT_FALSE(ReadTrajectoryCsv(TempDir() + "/missing.csv").ok());
}

TEST(Files, AtomicWritesLeaveNoTemporaryAndImagesRoundTrip) {
  const std::string dir = TempDir() + "/atomic";
  ASSERT_TRUE(MakeDirectories(dir).ok());
  cv::Mat rgb(4, 5, CV_8UC3, cv::Scalar(10, 20, 30));
  ASSERT_TRUE(WriteImageAtomic(dir + "/a.png", rgb).ok());
  cv::Mat value(3, 3, CV_32FC1, cv::Scalar(0.25f));
  value.at<float>(1, 1) = std::numeric_limits<float>::quiet_NaN();
  ASSERT_TRUE(WriteImageAtomic(dir + "/v.tiff", value).ok());
  auto names = ListFiles(dir, "");
  ASSERT_TRUE(names.ok());
  EXPECT_EQ(*names, (std::vector<std::string>{"a.png", "v.tiff"}));
  auto back = ReadImage(dir + "/a.png");
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->at<cv::Vec3b>(0, 0), cv::Vec3b(10, 20, 30));  // RGB in, RGB out
  auto v = ReadImage(dir + "/v.tiff");
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(v->type(), CV_32FC1);
  EXPECT_FLOAT_EQ(v->at<float>(0, 0), 0.25f);
  EXPECT_TRUE(std::isnan(v->at<float>(1, 1)));
  // Same image, same bytes.
  ASSERT_TRUE(WriteImageAtomic(dir + "/b.png", rgb).ok());
  EXPECT_EQ(*FileChecksum(dir + "/a.png"), *FileChecksum(dir + "/b.png"));
  EXPECT_FALSE(WriteFileAtomic("/nonexistent_dir/x.txt", "x").ok());
}

}  // namespace
}  // namespace roughlabel::io
