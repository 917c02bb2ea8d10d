// End-to-end: `roughlabel dataset` on a hand-made label directory (SPEC §10 layout).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "roughlabel/io/files.h"
#include "roughlabel/io/label_layout.h"
#include "tests/test_util.h"

namespace roughlabel {
namespace {

namespace fs = std::filesystem;
using testing_util::MakeTempDir;
using testing_util::RunRoughlabel;

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Lines(const std::string& path) {
  std::vector<std::string> lines;
  std::istringstream in(Slurp(path));
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) lines.push_back(line);
  return lines;
}

std::string Name(int index) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%06d.png", index);
  return buf;
}

// Every labeled frame has the same classes: class 0 on 200 px, class 1 on 100 px, class 2 on
// 50 px, no class 3, in a w x h image. Eq. 5.3: freq = 200/S, 100/S, 50/S (S = w h, each class
// in every image), median 100/S -> weights 0.5, 1, 2, and 0 for the absent class 3.
cv::Mat MakeLabels(int w, int h) {
  cv::Mat labels(h, w, CV_8UC1, cv::Scalar(4));
  int k = 0;
  for (int r = h - 1; r >= 0 && k < 350; --r) {
    for (int c = w / 2 - 10; c < w / 2 + 10 && k < 350; ++c, ++k) {
      labels.at<uint8_t>(r, c) = k < 200 ? 0 : k < 300 ? 1 : 2;
    }
  }
  return labels;
}

// Frames 0..12: speeds 9, 19, 29 km/h in groups; frame 5 has no label (reason in frames.csv),
// frame 12 has a label image without any labeled pixel.
std::string MakeSession(const std::string& name, int w, int h) {
  const std::string dir = MakeTempDir(name) + "/session";
  EXPECT_TRUE(io::MakeDirectories(dir + "/images").ok());
  EXPECT_TRUE(io::MakeDirectories(dir + "/labels_imu").ok());
  std::string csv =
      "index,stamp,corrected_stamp,start_index,mean_speed_mps,labeled_pixels,reason\n";
  for (int i = 0; i <= 12; ++i) {
    cv::Mat image(h, w, CV_8UC3, cv::Scalar(10 * i, 100, 200));
    EXPECT_TRUE(io::WriteImageAtomic(dir + "/images/" + Name(i), image).ok());
    const double speed = i < 4 ? 2.5 : i < 8 ? 5.3 : 8.0;
    std::string reason;
    if (i == 5) {
      reason = "\"no path point in the image, robot stopped\"";
    } else if (i == 12) {
      EXPECT_TRUE(io::WriteImageAtomic(dir + "/labels_imu/" + Name(i),
                                       cv::Mat(h, w, CV_8UC1, cv::Scalar(4)))
                      .ok());
    } else {
      EXPECT_TRUE(io::WriteImageAtomic(dir + "/labels_imu/" + Name(i), MakeLabels(w, h)).ok());
    }
    csv += std::to_string(i) + "," + std::to_string(0.1 * i) + "," + std::to_string(0.1 * i) + "," +
           std::to_string(20 * i) + "," + std::to_string(speed) + "," +
           (i == 5 || i == 12 ? "0" : "350") + "," + reason + "\n";
  }
  EXPECT_TRUE(io::WriteFileAtomic(dir + "/frames.csv", csv).ok());
  return dir;
}

const char* kSmallFlags =
    " --split_block_frames 3 --subimage_width 100 --subimage_height 40 --patch_size 16"
    " --patch_stride 8 --patch_region_width 100 --patch_region_height 30"
    " --patch_bottom_margin 8 --patch_min_labeled 0.5";

TEST(DatasetE2eTest, BuildsSplitsWeightsBracketsCropsAndPatches) {
  const std::string session = MakeSession("ok", 160, 120);
  const std::string out = session + "/../dataset";
  const auto r =
      RunRoughlabel("dataset --labels " + session + " --out " + out + " --seed 3" + kSmallFlags);
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(r.stdout_text.find("11 labeled frames used of 13"), std::string::npos) << r.stdout_text;
  const nlohmann::json j = nlohmann::json::parse(Slurp(out + "/dataset.json"));
  EXPECT_EQ(j["frames_used"].get<int>(), 11);
  EXPECT_EQ(j["frames_unlabeled"].get<int>(), 2);
  // Blocks of at most 3 consecutive labeled frames: 0-2, 3-4, 6-8, 9-11.
  EXPECT_EQ(j["split"]["blocks"].get<int>(), 4);

  const nlohmann::json w = nlohmann::json::parse(Slurp(out + "/class_weights.json"));
  EXPECT_DOUBLE_EQ(w["weights"][0].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(w["weights"][1].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(w["weights"][2].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(w["weights"][3].get<double>(), 0.0);
  EXPECT_NE(Slurp(out + "/class_weights.prototxt").find("class_weighting: 2.000000"),
            std::string::npos);

  // Manifest: every used frame once; blocks share a split.
  std::map<int, std::string> split_of;
  const std::vector<std::string> manifest = Lines(out + "/manifest.csv");
  ASSERT_EQ(manifest.size(), 12u);
  for (size_t k = 1; k < manifest.size(); ++k) {
    const auto fields = io::SplitCsvLine(manifest[k]);
    split_of[std::stoi(fields[0])] = fields[1];
  }
  EXPECT_EQ(split_of.count(5), 0u);
  EXPECT_EQ(split_of.count(12), 0u);
  for (const auto& block : std::vector<std::vector<int>>{{0, 1, 2}, {3, 4}, {6, 7, 8}, {9, 10, 11}})
    for (int i : block) EXPECT_EQ(split_of[i], split_of[block[0]]) << "frame " << i;

  // List files pair existing images and labels; together they cover the 11 frames.
  size_t listed = 0;
  for (const char* split : {"train", "val", "test"}) {
    for (const std::string& line : Lines(out + "/lists/resized_" + std::string(split) + ".txt")) {
      const std::string image = line.substr(0, line.find(' '));
      const std::string label = line.substr(line.find(' ') + 1);
      EXPECT_TRUE(fs::exists(image)) << image;
      EXPECT_TRUE(fs::exists(label)) << label;
      ++listed;
    }
  }
  EXPECT_EQ(listed, 11u);
  auto resized = io::ReadImage(out + "/resized/labels/000000.png");
  ASSERT_TRUE(resized.ok());
  EXPECT_EQ(resized->cols, 480);
  EXPECT_EQ(resized->rows, 360);
  auto sub = io::ReadImage(out + "/subimage/images/000003.png");
  ASSERT_TRUE(sub.ok());
  EXPECT_EQ(sub->cols, 100);
  EXPECT_EQ(sub->rows, 40);
  EXPECT_EQ(sub->channels(), 3);

  // Speed brackets: 9 km/h -> 00-10, 19 km/h -> 10-20 (frame 5 has no label), 29 -> 20-30.
  ASSERT_EQ(j["speed_brackets"].size(), 4u);
  auto bracket_frames = [&](int b) {
    const auto& f = j["speed_brackets"][b]["frames"];
    return f["train"].get<int>() + f["val"].get<int>() + f["test"].get<int>();
  };
  EXPECT_EQ(bracket_frames(0), 4);
  EXPECT_EQ(bracket_frames(1), 3);
  EXPECT_EQ(bracket_frames(2), 4);
  EXPECT_EQ(bracket_frames(3), 0);
  EXPECT_TRUE(fs::exists(out + "/brackets/10-20kmh/class_weights.json"));
  EXPECT_FALSE(fs::exists(out + "/brackets/30-40kmh"));

  // Patches: kept ones are at least 50 % labeled here; 16x16 images.
  const std::vector<std::string> patches = Lines(out + "/patches/patches.csv");
  ASSERT_GT(patches.size(), 1u);
  const auto first = io::SplitCsvLine(patches[1]);
  EXPECT_GE(std::stod(first[5]), 0.5);
  auto patch = io::ReadImage(out + "/" + first[0]);
  ASSERT_TRUE(patch.ok()) << first[0];
  EXPECT_EQ(patch->cols, 16);

  // Same seed: same split. A rerun is refused without --overwrite; with it, it replaces only
  // the earlier dataset's own files (a user's file stays, an old patch does not).
  const std::string manifest_text = Slurp(out + "/manifest.csv");
  const std::string args = "dataset --labels " + session + " --out " + out + " --seed 3";
  auto again = RunRoughlabel(args + kSmallFlags);
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.stderr_text.find("pass --overwrite"), std::string::npos) << again.stderr_text;
  ASSERT_TRUE(io::WriteFileAtomic(out + "/notes.txt", "mine").ok());
  ASSERT_TRUE(io::WriteFileAtomic(out + "/lists/mine.txt", "mine too").ok());
  again = RunRoughlabel(args + " --overwrite --patches=false" + kSmallFlags);
  ASSERT_EQ(again.exit_code, 0) << again.stderr_text;
  EXPECT_FALSE(fs::exists(out + "/patches"));
  EXPECT_EQ(Slurp(out + "/notes.txt"), "mine");
  EXPECT_EQ(Slurp(out + "/lists/mine.txt"), "mine too");
  again = RunRoughlabel(args + " --overwrite" + kSmallFlags);
  ASSERT_EQ(again.exit_code, 0) << again.stderr_text;
  EXPECT_EQ(Slurp(out + "/manifest.csv"), manifest_text);
  // --out inside the label folder, or the label folder inside --out: refused.
  for (const std::string& bad : {session + "/dataset", fs::path(session).parent_path().string()}) {
    again = RunRoughlabel("dataset --labels " + session + " --out " + bad + kSmallFlags);
    EXPECT_EQ(again.exit_code, 1) << bad;
    EXPECT_NE(again.stderr_text.find("the input --labels"), std::string::npos) << again.stderr_text;
  }
  for (const auto& entry : fs::directory_iterator(fs::path(out).parent_path())) {
    EXPECT_EQ(entry.path().string().find(".partial."), std::string::npos) << entry.path();
  }
}

TEST(DatasetE2eTest, FrameSplitAndFiveKmhBrackets) {
  const std::string session = MakeSession("frame", 160, 120);
  const std::string out = session + "/../dataset";
  const auto r = RunRoughlabel("dataset --labels " + session + " --out " + out +
                               " --split_by=frame --bracket_kmh=5 --patches=false" + kSmallFlags);
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const nlohmann::json j = nlohmann::json::parse(Slurp(out + "/dataset.json"));
  EXPECT_EQ(j["split"]["blocks"].get<int>(), 11);
  EXPECT_EQ(j["speed_brackets"].size(), 8u);
  EXPECT_EQ(j["speed_brackets"][1]["name"], "05-10kmh");
  EXPECT_FALSE(fs::exists(out + "/patches"));
}

TEST(DatasetE2eTest, SeveralSessionsNeverShareABlock) {
  const std::string a = MakeSession("two_a", 160, 120);
  const std::string b = MakeSession("two_b", 160, 120);
  const std::string out = a + "/../dataset";
  const auto r = RunRoughlabel("dataset --labels " + a + "," + b + " --out " + out + kSmallFlags);
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const nlohmann::json j = nlohmann::json::parse(Slurp(out + "/dataset.json"));
  EXPECT_EQ(j["frames_used"].get<int>(), 22);
  EXPECT_EQ(j["split"]["blocks"].get<int>(), 8);  // 4 per session
  EXPECT_EQ(j["labels_dirs"].size(), 2u);
  EXPECT_TRUE(fs::exists(out + "/resized/labels/s1_000011.png"));
  const std::vector<std::string> manifest = Lines(out + "/manifest.csv");
  ASSERT_EQ(manifest.size(), 23u);
  EXPECT_EQ(io::SplitCsvLine(manifest.back()).back(), "1");  // session column
}

TEST(DatasetE2eTest, DefaultGeometryFitsTheCameraImage) {
  const std::string session = MakeSession("full", 1024, 544);
  const std::string out = session + "/../dataset";
  const auto r = RunRoughlabel("dataset --labels " + session + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  auto sub = io::ReadImage(out + "/subimage/labels/000000.png");
  ASSERT_TRUE(sub.ok());
  EXPECT_EQ(sub->cols, 726);
  EXPECT_EQ(sub->rows, 300);
}

TEST(DatasetE2eTest, BadInputNamesTheFileAndWritesNothing) {
  std::string session = MakeSession("bad_image", 160, 120);
  std::string out = session + "/../dataset";
  fs::remove(session + "/images/000007.png");
  auto r = RunRoughlabel("dataset --labels " + session + " --out " + out + kSmallFlags);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("000007.png"), std::string::npos) << r.stderr_text;
  EXPECT_FALSE(fs::exists(out));

  session = MakeSession("bad_size", 160, 120);
  out = session + "/../dataset";
  ASSERT_TRUE(
      io::WriteImageAtomic(session + "/images/000002.png", cv::Mat(60, 80, CV_8UC3, cv::Scalar(0)))
          .ok());
  r = RunRoughlabel("dataset --labels " + session + " --out " + out + kSmallFlags);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("size mismatch"), std::string::npos) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("images/000002.png"), std::string::npos) << r.stderr_text;
  EXPECT_FALSE(fs::exists(out));

  session = MakeSession("bad_value", 160, 120);
  cv::Mat labels = MakeLabels(160, 120);
  labels.at<uint8_t>(0, 0) = 9;
  ASSERT_TRUE(io::WriteImageAtomic(session + "/labels_imu/000004.png", labels).ok());
  r = RunRoughlabel("dataset --labels " + session + " --out " + session + "/../d" + kSmallFlags);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("labels_imu/000004.png"), std::string::npos) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("value 9"), std::string::npos) << r.stderr_text;

  // Labeled in frames.csv but no label image; and an --out that is not a dataset.
  session = MakeSession("bad_missing", 160, 120);
  fs::remove(session + "/labels_imu/000001.png");
  r = RunRoughlabel("dataset --labels " + session + " --out " + session + "/../d" + kSmallFlags);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("labels_imu/000001.png is missing"), std::string::npos)
      << r.stderr_text;
  r = RunRoughlabel("dataset --labels " + session + " --out " + session + kSmallFlags);
  EXPECT_EQ(r.exit_code, 1);
}

}  // namespace
}  // namespace roughlabel
