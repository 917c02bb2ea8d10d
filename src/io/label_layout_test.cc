#include "roughlabel/io/label_layout.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

namespace roughlabel::io {
namespace {

TEST(LabelLayout, FrameNamesAndPaths) {
  EXPECT_EQ(FrameStem(42), "000042");
  EXPECT_EQ(FrameStem(1234567), "1234567");
  EXPECT_EQ(FrameFileName(7, ".tiff"), "000007.tiff");
  const LabelLayout layout("out/lab");
  EXPECT_EQ(layout.Path(kFramesCsv), "out/lab/frames.csv");
  EXPECT_EQ(layout.Path(kLabelsImuDir), "out/lab/labels_imu");
  EXPECT_EQ(layout.FramePath(kImagesDir, 3, ".png"), "out/lab/images/000003.png");
  EXPECT_EQ(layout.PlotPath(kPathPlot), "out/lab/plots/path.png");
}

std::vector<FrameRow> Rows() {
  FrameRow labeled;
  labeled.index = 0;
  labeled.stamp_s = 100.25;
  labeled.corrected_stamp_s = 100.285;
  labeled.start_index = 17;
  labeled.mean_speed_mps = 1.5;
  labeled.labeled_pixels = 1200;
  labeled.p2p_pixels = 900;
  FrameRow stopped;
  stopped.index = 1;
  stopped.stamp_s = 100.35;
  stopped.corrected_stamp_s = 100.385;
  stopped.reason = "no_imu";
  stopped.p2p_note = "no_depth";
  return {labeled, stopped};
}

TEST(FramesCsv, WritesTheSpecColumns) {
  EXPECT_EQ(FormatFramesCsv(Rows(), false),
            "index,stamp,corrected_stamp,start_index,mean_speed_mps,labeled_pixels,reason\n"
            "0,100.250000000,100.285000000,17,1.500000,1200,\n"
            "1,100.350000000,100.385000000,,,0,no_imu\n");
  EXPECT_EQ(FormatFramesCsv(Rows(), true),
            "index,stamp,corrected_stamp,start_index,mean_speed_mps,labeled_pixels,reason,"
            "p2p_pixels,p2p_note\n"
            "0,100.250000000,100.285000000,17,1.500000,1200,,900,\n"
            "1,100.350000000,100.385000000,,,0,no_imu,,no_depth\n");
}

TEST(FramesCsv, ReadsWhatItWrites) {
  for (bool p2p : {false, true}) {
    auto table = ParseFramesCsv(FormatFramesCsv(Rows(), p2p), "frames.csv");
    ASSERT_TRUE(table.ok()) << table.status().message();
    EXPECT_EQ(table->has_p2p, p2p);
    ASSERT_EQ(table->rows.size(), 2u);
    const FrameRow& a = table->rows[0];
    const FrameRow& b = table->rows[1];
    EXPECT_EQ(a.index, 0);
    EXPECT_DOUBLE_EQ(a.stamp_s, 100.25);
    EXPECT_DOUBLE_EQ(a.corrected_stamp_s, 100.285);
    EXPECT_EQ(a.start_index, 17);
    EXPECT_DOUBLE_EQ(a.mean_speed_mps, 1.5);
    EXPECT_EQ(a.labeled_pixels, 1200);
    EXPECT_EQ(a.reason, "");
    EXPECT_EQ(a.p2p_pixels, p2p ? 900 : -1);
    EXPECT_EQ(b.index, 1);
    EXPECT_EQ(b.start_index, -1);
    EXPECT_TRUE(std::isnan(b.mean_speed_mps));
    EXPECT_EQ(b.reason, "no_imu");
    EXPECT_EQ(b.p2p_note, p2p ? "no_depth" : "");
  }
}

TEST(FramesCsv, ReadsByNameQuotedFieldsAndBlankLines) {
  const std::string text =
      "reason,labeled_pixels,mean_speed_mps,start_index,corrected_stamp,stamp,index,extra\n"
      "\n"
      "\"stopped, really\",0,nan,,1.1,1.1,4,x\n";
  auto t = ParseFramesCsv(text, "frames.csv");
  ASSERT_TRUE(t.ok()) << t.status().message();
  ASSERT_EQ(t->rows.size(), 1u);
  EXPECT_EQ(t->rows[0].index, 4);
  EXPECT_EQ(t->rows[0].reason, "stopped, really");
  EXPECT_TRUE(std::isnan(t->rows[0].mean_speed_mps));
}

TEST(FramesCsv, ErrorsNameTheColumnAndLine) {
  auto a = ParseFramesCsv("stamp,speed\n1,2\n", "frames.csv");
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.status().message().find("no `index` column"), std::string::npos);
  auto b = ParseFramesCsv(
      "index,stamp,corrected_stamp,start_index,mean_speed_mps,reason\n0,1,1,,2,\n", "f.csv");
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.status().message().find("no `labeled_pixels` column"), std::string::npos)
      << b.status().message();
  const std::string header =
      "index,stamp,corrected_stamp,start_index,mean_speed_mps,labeled_pixels,reason\n";
  auto c = ParseFramesCsv(header + "0,1,1,,2,5,\nx,1,1,,2,5,\n", "frames.csv");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("frames.csv line 3: index 'x'"), std::string::npos)
      << c.status().message();
  auto d = ParseFramesCsv(header + "0,1,1,,fast,5,\n", "frames.csv");
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.status().message().find("mean_speed_mps 'fast' is not a number"), std::string::npos)
      << d.status().message();
  EXPECT_FALSE(ParseFramesCsv("", "frames.csv").ok());
  EXPECT_FALSE(ParseFramesCsv(header.substr(0, header.size() - 1) + ",p2p_pixels\n", "f").ok());
}

TEST(FramesCsv, FileRoundTrip) {
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("roughlabel_layout_test_" + std::to_string(getpid())))
                              .string();
  std::filesystem::create_directories(dir);
  const LabelLayout layout(dir);
  ASSERT_TRUE(WriteFramesCsv(layout, Rows(), true).ok());
  auto back = ReadFramesCsv(layout);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(FormatFramesCsv(back->rows, true), FormatFramesCsv(Rows(), true));
  std::filesystem::remove_all(dir);
}

TEST(FramesCsv, RefusesInfiniteNumbersAndNegativeCounts) {
  const std::string header =
      "index,stamp,corrected_stamp,start_index,mean_speed_mps,labeled_pixels,reason\n";
  for (const std::string row :
       {"0,inf,1,,2,5,", "0,1,1e999,,2,5,", "0,1,1,,-inf,5,", "0,1,1,,2,-5,", "0,1,1,-7,2,5,"}) {
    const auto bad = ParseFramesCsv(header + row + "\n", "frames.csv");
    ASSERT_FALSE(bad.ok()) << row;
    EXPECT_NE(bad.status().message().find("frames.csv line 2"), std::string::npos)
        << bad.status().message();
  }
}

}  // namespace
}  // namespace roughlabel::io
