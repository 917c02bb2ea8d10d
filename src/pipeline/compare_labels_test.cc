#include "roughlabel/pipeline/compare_labels.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "roughlabel/io/files.h"

namespace roughlabel::pipeline {
namespace {
namespace fs = std::filesystem;

TEST(CompareLabelSets, CountsOverTheUnionOfLabeledPixels) {
  const std::string root =
      (fs::temp_directory_path() / ("roughlabel_compare_" + std::to_string(getpid()))).string();
  ASSERT_TRUE(io::MakeDirectories(root + "/a/labels_imu").ok());
  ASSERT_TRUE(io::MakeDirectories(root + "/b/labels_imu").ok());
  // Frame 0: a = [0 1 4 4], b = [0 2 2 4]: union 3, both 2, equal 1.
  cv::Mat a0 = (cv::Mat_<uint8_t>(1, 4) << 0, 1, 4, 4);
  cv::Mat b0 = (cv::Mat_<uint8_t>(1, 4) << 0, 2, 2, 4);
  // Frame 1 only in a: 2 labeled pixels, none in b.
  cv::Mat a1 = (cv::Mat_<uint8_t>(1, 4) << 3, 3, 4, 4);
  ASSERT_TRUE(io::WriteImageAtomic(root + "/a/labels_imu/000000.png", a0).ok());
  ASSERT_TRUE(io::WriteImageAtomic(root + "/b/labels_imu/000000.png", b0).ok());
  ASSERT_TRUE(io::WriteImageAtomic(root + "/a/labels_imu/000001.png", a1).ok());
  auto result = CompareLabelSets(root + "/a", root + "/b", "labels_imu", 4);
  ASSERT_TRUE(result.ok()) << result.status().message();
  EXPECT_EQ(result->frames, 2);
  EXPECT_EQ(result->union_pixels, 5);
  EXPECT_EQ(result->both_pixels, 2);
  EXPECT_EQ(result->equal_pixels, 1);
  EXPECT_DOUBLE_EQ(result->agreement(), 0.2);

  cv::Mat wrong = (cv::Mat_<uint8_t>(2, 2) << 0, 0, 0, 0);
  ASSERT_TRUE(io::WriteImageAtomic(root + "/b/labels_imu/000001.png", wrong).ok());
  auto mismatch = CompareLabelSets(root + "/a", root + "/b", "labels_imu", 4);
  ASSERT_FALSE(mismatch.ok());
  EXPECT_NE(mismatch.status().message().find("000001.png"), std::string::npos);
}

}  // namespace
}  // namespace roughlabel::pipeline
