#include "roughlabel/io/files.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string_view>
#include <thread>
#include <vector>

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

TEST(Files, TrajectoryCsvRefusesNonFiniteNumbersAndWrongColumnCounts) {
  const std::string header = "t,x,y,theta\n0,0,0,0\n";
  for (const std::string row :
       {"0.1,nan,0,0", "0.1,0,inf,0", "0.1,0,0,1e999", "0.1,1,2,3,4", "0.1,1,2,3x", "0.1,,2,3"}) {
    const auto bad = ParseTrajectoryCsv(header + row + "\n", "path.csv");
    ASSERT_FALSE(bad.ok()) << row;
    EXPECT_NE(bad.status().message().find("path.csv:3"), std::string::npos)
        << row << ": " << bad.status().message();
  }
  const auto spaced = ParseTrajectoryCsv("0, 0, 0, 0\n0.1 ,1,2,3\n", "path.csv");
  ASSERT_TRUE(spaced.ok()) << spaced.status().message();
  EXPECT_EQ((*spaced)[1].x_m, 1.0);
}

TEST(Files, ReadingADirectoryIsAnError) {
  const auto dir = ReadFile(TempDir());
  ASSERT_FALSE(dir.ok());
  EXPECT_NE(dir.status().message().find("is a directory"), std::string::npos)
      << dir.status().message();
}

TEST(Files, ReadFileGivesEveryByteOfAFileAnEmptyFileAndAPipe) {
  std::string bytes;
  for (int i = 0; i < 200000; ++i) bytes += static_cast<char>(i * 7 % 256);  // NULs too
  const std::string file = TempDir() + "/bytes.bin";
  ASSERT_TRUE(
      WriteFileAtomic(file, std::vector<std::string_view>{std::string_view(bytes).substr(0, 1000),
                                                          std::string_view(bytes).substr(1000)})
          .ok());
  const auto back = ReadFile(file);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_TRUE(*back == bytes);
  std::ofstream(TempDir() + "/empty.txt");
  const auto empty = ReadFile(TempDir() + "/empty.txt");
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty->empty());
  // A FIFO has no size: read to its end in chunks.
  const std::string fifo = TempDir() + "/fifo";
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] { std::ofstream(fifo, std::ios::binary) << bytes; });
  const auto piped = ReadFile(fifo);
  writer.join();
  ASSERT_TRUE(piped.ok()) << piped.status().message();
  EXPECT_EQ(piped->size(), bytes.size());
  EXPECT_TRUE(*piped == bytes);
}

TEST(Files, AFailedRenameSaysWhy) {
  // The target is a non-empty directory: rename(2) fails with EISDIR / ENOTEMPTY.
  const std::string target = TempDir() + "/occupied";
  ASSERT_TRUE(MakeDirectories(target + "/inside").ok());
  const Status s = WriteFileAtomic(target, "x");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message().find("Success"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("cannot move"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("directory"), std::string::npos) << s.message();
}

TEST(Files, ReadImageRefusesADecompressionBomb) {
  // A PNG header declaring 16000 x 16000 (256 megapixels), no pixel data behind it.
  std::string png = "\x89PNG\r\n\x1a\n";
  png += std::string("\0\0\0\x0dIHDR", 8);
  png += std::string("\0\0\x3e\x80\0\0\x3e\x80\x08\x02\0\0\0", 13);
  png += std::string(1000, '\0');
  const std::string file = TempDir() + "/bomb.png";
  std::ofstream(file, std::ios::binary) << png;
  const auto bomb = ReadImage(file);
  ASSERT_FALSE(bomb.ok());
  EXPECT_NE(bomb.status().message().find("decompression bomb"), std::string::npos)
      << bomb.status().message();
  std::ofstream(TempDir() + "/text.png") << "not an image";
  EXPECT_FALSE(ReadImage(TempDir() + "/text.png").ok());
}

}  // namespace
}  // namespace roughlabel::io
