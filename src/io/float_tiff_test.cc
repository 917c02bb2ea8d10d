#include "roughlabel/io/float_tiff.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <vector>

namespace roughlabel::io {
namespace {

TEST(FloatTiff, RoundTripsBitExactlyAndCompresses) {
  cv::Mat m(200, 130, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  for (int r = 100; r < 200; ++r) {
    for (int c = 10; c < 120; ++c) m.at<float>(r, c) = 0.25f * (r / 10);
  }
  m.at<float>(0, 0) = -std::numeric_limits<float>::infinity();
  const auto bytes = EncodeFloatTiff(m);
  ASSERT_TRUE(bytes.ok()) << bytes.status().message();
  EXPECT_LT(bytes->size(), m.total() * 4 / 3);
  const std::vector<uint8_t> buf(bytes->begin(), bytes->end());
  const cv::Mat back = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_32FC1);
  ASSERT_EQ(back.size(), m.size());
  EXPECT_EQ(std::memcmp(back.data, m.data, m.total() * 4), 0);
  // Deterministic.
  EXPECT_EQ(*EncodeFloatTiff(m), *bytes);
  // A view (not continuous) works too.
  const cv::Mat roi = m(cv::Rect(5, 5, 50, 60));
  const auto roi_bytes = EncodeFloatTiff(roi);
  ASSERT_TRUE(roi_bytes.ok());
  const cv::Mat roi_back = cv::imdecode(std::vector<uint8_t>(roi_bytes->begin(), roi_bytes->end()),
                                        cv::IMREAD_UNCHANGED);
  ASSERT_EQ(roi_back.size(), roi.size());
  EXPECT_EQ(std::memcmp(roi_back.data, roi.clone().data, roi.total() * 4), 0);
}

TEST(FloatTiff, RejectsOtherTypes) {
  EXPECT_FALSE(EncodeFloatTiff(cv::Mat(3, 3, CV_8UC1)).ok());
  EXPECT_FALSE(EncodeFloatTiff(cv::Mat()).ok());
}

}  // namespace
}  // namespace roughlabel::io
