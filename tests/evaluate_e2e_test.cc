// End-to-end: `roughlabel evaluate` on hand-made label directories, and the library call.
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "roughlabel/io/files.h"
#include "roughlabel/pipeline/evaluate_dirs.h"
#include "tests/test_util.h"

namespace roughlabel {
namespace {

using testing_util::MakeTempDir;
using testing_util::RunRoughlabel;

cv::Mat Labels(int rows, int cols, std::initializer_list<int> values) {
  cv::Mat m(rows, cols, CV_8UC1);
  auto it = values.begin();
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m.at<uint8_t>(r, c) = static_cast<uint8_t>(*it++);
  return m;
}

void Write(const std::string& path, const cv::Mat& m) {
  ASSERT_TRUE(io::MakeDirectories(path.substr(0, path.rfind('/'))).ok());
  ASSERT_TRUE(io::WriteImageAtomic(path, m).ok()) << path;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// gt (a label output dir, labels_imu/):   000000: 0 0 1 / 1 2 4    000001: 4 4 / 4 4
// pred (plain PNGs, other zero padding):  0:      0 1 1 / 0 2 3    1:      1 1 / 1 1
// Frame 1 is all no-information: it contributes nothing. Hand-computed metrics: see
// MetricsTest.HandComputedWithAbsentClassAndIgnoredPixel (global 3/5, class avg 2/3,
// IoU 1/3, 1/3, 1, class 3 absent, mean IoU 5/9).
struct Fixture {
  std::string gt, pred;
};

Fixture MakeFixture(const std::string& name) {
  Fixture f;
  const std::string root = MakeTempDir(name);
  f.gt = root + "/gt";
  f.pred = root + "/pred";
  Write(f.gt + "/labels_imu/000000.png", Labels(2, 3, {0, 0, 1, 1, 2, 4}));
  Write(f.gt + "/labels_imu/000001.png", Labels(2, 2, {4, 4, 4, 4}));
  Write(f.pred + "/0.png", Labels(2, 3, {0, 1, 1, 0, 2, 3}));
  Write(f.pred + "/1.png", Labels(2, 2, {1, 1, 1, 1}));
  return f;
}

TEST(EvaluateE2eTest, TableAndJsonFileWithHandComputedMetrics) {
  const Fixture f = MakeFixture("ok");
  const std::string json_path = f.gt + "/../metrics.json";
  const auto r =
      RunRoughlabel("evaluate --gt " + f.gt + " --pred " + f.pred + " --json " + json_path);
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(r.stdout_text.find("Global Acc 0.60000"), std::string::npos) << r.stdout_text;
  EXPECT_NE(r.stdout_text.find("absent"), std::string::npos) << r.stdout_text;
  const nlohmann::json j = nlohmann::json::parse(Slurp(json_path));
  EXPECT_DOUBLE_EQ(j["global_acc"].get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(j["class_avg_acc"].get<double>(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(j["mean_iou"].get<double>(), 5.0 / 9.0);
  EXPECT_DOUBLE_EQ(j["per_class_iou"][0].get<double>(), 1.0 / 3.0);
  EXPECT_TRUE(j["per_class_iou"][3].is_null());
  EXPECT_EQ(j["absent_classes"], nlohmann::json::array({3}));
  EXPECT_EQ(j["pixels"].get<int>(), 5);
  EXPECT_EQ(j["images"].get<int>(), 2);
  EXPECT_EQ(j["confusion"][1][0].get<int>(), 1);
  EXPECT_DOUBLE_EQ(j["confusion_normalized"][0][1].get<double>(), 0.5);
  EXPECT_TRUE(j["confusion_normalized"][3][3].is_null());
  EXPECT_EQ(j["per_image"][1]["pixels"].get<int>(), 0);

  // --json alone: JSON on stdout; --json_file: the same file form.
  const auto s = RunRoughlabel("evaluate --gt " + f.gt + " --pred " + f.pred + " --json");
  ASSERT_EQ(s.exit_code, 0) << s.stderr_text;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(s.stdout_text)["mean_iou"].get<double>(), 5.0 / 9.0);
  const auto t = RunRoughlabel("evaluate --gt " + f.gt + " --pred " + f.pred +
                               " --json_file=" + json_path + "2");
  ASSERT_EQ(t.exit_code, 0) << t.stderr_text;
  EXPECT_EQ(Slurp(json_path + "2"), Slurp(json_path));
}

TEST(EvaluateE2eTest, LibraryCallAndSubdir) {
  Fixture f = MakeFixture("lib");
  Write(f.gt + "/labels_p2p/000000.png", Labels(2, 3, {0, 1, 1, 0, 2, 3}));
  Write(f.gt + "/labels_p2p/000001.png", Labels(2, 2, {1, 1, 1, 1}));
  pipeline::EvaluateOptions options;
  options.gt_dir = f.gt;  // labels_imu
  options.pred_dir = f.gt;
  options.pred_subdir = "labels_p2p";
  auto result = pipeline::EvaluateDirectories(options);
  ASSERT_TRUE(result.ok()) << result.status().message();
  EXPECT_DOUBLE_EQ(*result->metrics.global_accuracy, 0.6);
  EXPECT_NE(result->pred_dir.find("labels_p2p"), std::string::npos);
  const std::string table = evaluation::FormatComparisonTable({"p2p vs imu"}, {result->metrics});
  EXPECT_NE(table.find("0.55556"), std::string::npos) << table;
  // The same through the command line.
  const auto r = RunRoughlabel("evaluate --gt " + f.gt + " --pred " + f.gt +
                               " --pred_subdir labels_p2p --json");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(r.stdout_text)["global_acc"].get<double>(), 0.6);
}

TEST(EvaluateE2eTest, SimulateOutputUsesTruthDirectory) {
  const Fixture f = MakeFixture("sim");
  const std::string sim = f.gt + "/../sim";
  Write(sim + "/truth/terrain_p2p_class/0.png", Labels(2, 3, {0, 0, 1, 1, 2, 4}));
  pipeline::EvaluateOptions options;
  options.gt_dir = sim;
  options.pred_dir = f.pred;
  options.allow_unpaired = true;  // the prediction also has frame 1
  auto result = pipeline::EvaluateDirectories(options);
  ASSERT_TRUE(result.ok()) << result.status().message();
  EXPECT_NE(result->gt_dir.find("truth/terrain_p2p_class"), std::string::npos);
  EXPECT_EQ(result->images.size(), 1u);
  ASSERT_EQ(result->unpaired.size(), 1u);
  EXPECT_NE(result->unpaired[0].find("1.png"), std::string::npos);
  EXPECT_DOUBLE_EQ(*result->metrics.global_accuracy, 0.6);
}

// Issue 20 part 0: p2p labels scored inside the labels, with coverage and range bins.
//   pixel        0    1    2    3    4    5
//   truth        0    1    2    3    4    0      (4 = no information: ignored)
//   p2p          0    1    4    3    4    1      (4 = no p2p class: skipped)
//   imu value    1    1    1    1    NaN  1      (labeled: 0, 1, 2, 3, 5)
//   range (m)    2    7    12   25   3    NaN
// Counted: 0 (right), 1 (right), 3 (right), 5 (wrong) -> global 3/4. Coverage: frame 0 has 5
// labeled pixels of which 4 have a p2p class; frame 1 has 2 labeled pixels and no p2p image
// -> 4/7. Bins: 0-5 m {0}, 5-10 m {1}, 10-20 m {} (pixel 2 skipped), >20 m {3}; 5 in none.
TEST(EvaluateE2eTest, P2PLabelsScoredInsideTheLabelsWithCoverageAndRangeBins) {
  const std::string root = MakeTempDir("p2p_inside");
  const std::string sim = root + "/sim", labels = root + "/labels";
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Write(sim + "/truth/terrain_p2p_class/000000.png", Labels(1, 6, {0, 1, 2, 3, 4, 0}));
  Write(sim + "/truth/range/000000.tiff", (cv::Mat_<float>(1, 6) << 2, 7, 12, 25, 3, nan));
  Write(labels + "/labels_p2p/000000.png", Labels(1, 6, {0, 1, 4, 3, 4, 1}));
  Write(labels + "/labels_imu_value/000000.tiff", (cv::Mat_<float>(1, 6) << 1, 1, 1, 1, nan, 1));
  Write(labels + "/labels_imu_value/000001.tiff", (cv::Mat_<float>(1, 2) << 1, 1));
  const auto result = pipeline::EvaluateP2PLabels(sim, labels);
  ASSERT_TRUE(result.ok()) << result.status().message();
  EXPECT_EQ(result->metrics.pixels, 4);
  EXPECT_DOUBLE_EQ(*result->metrics.global_accuracy, 0.75);
  ASSERT_TRUE(result->coverage.has_value());
  EXPECT_EQ(result->coverage->labeled, 7);
  EXPECT_EQ(result->coverage->valued, 4);
  ASSERT_EQ(result->range_metrics.size(), 4u);
  EXPECT_EQ(result->range_metrics[0].pixels, 1);
  EXPECT_DOUBLE_EQ(*result->range_metrics[0].global_accuracy, 1.0);
  EXPECT_EQ(result->range_metrics[1].pixels, 1);
  EXPECT_EQ(result->range_metrics[2].pixels, 0);
  EXPECT_FALSE(result->range_metrics[2].global_accuracy.has_value());
  EXPECT_EQ(result->range_metrics[3].pixels, 1);

  // The command line: the same numbers in the JSON, the tables in the text.
  const std::string cmd = "evaluate --gt " + sim + " --pred " + labels +
                          " --pred_subdir labels_p2p --allow_unpaired --skip_unpredicted";
  const auto r = RunRoughlabel(cmd + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const nlohmann::json j = nlohmann::json::parse(r.stdout_text);
  EXPECT_EQ(j["coverage"]["valued"].get<int>(), 4);
  EXPECT_NEAR(j["coverage"]["fraction"].get<double>(), 4.0 / 7.0, 1e-12);
  ASSERT_EQ(j["range_bins"].size(), 4u);
  EXPECT_EQ(j["range_bins"][3]["range"].get<std::string>(), ">20");
  EXPECT_EQ(j["range_bins"][3]["pixels"].get<int>(), 1);
  const auto text = RunRoughlabel(cmd);
  ASSERT_EQ(text.exit_code, 0) << text.stderr_text;
  EXPECT_NE(text.stdout_text.find("per range of the seen ground point"), std::string::npos);
  EXPECT_NE(text.stdout_text.find("coverage: 4 of 7 labeled pixels have a class (57.14 %)"),
            std::string::npos)
      << text.stdout_text;

  // A truth frame without its range truth is an error naming the file.
  Write(sim + "/truth/terrain_p2p_class/000001.png", Labels(1, 2, {0, 0}));
  Write(labels + "/labels_p2p/000001.png", Labels(1, 2, {0, 0}));
  const auto missing = pipeline::EvaluateP2PLabels(sim, labels);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("truth/range/000001.tiff"), std::string::npos)
      << missing.status().message();
}

TEST(EvaluateE2eTest, AllIgnoredGivesNullMetrics) {
  const std::string root = MakeTempDir("ignored");
  Write(root + "/gt/000003.png", Labels(1, 2, {4, 4}));
  Write(root + "/pred/000003.png", Labels(1, 2, {0, 4}));
  const auto r = RunRoughlabel("evaluate --gt " + root + "/gt --pred " + root + "/pred --json");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const nlohmann::json j = nlohmann::json::parse(r.stdout_text);
  EXPECT_TRUE(j["global_acc"].is_null());
  EXPECT_TRUE(j["mean_iou"].is_null());
  EXPECT_EQ(j["absent_classes"].size(), 4u);
}

TEST(EvaluateE2eTest, BadInputNamesTheFile) {
  const std::string root = MakeTempDir("bad");
  Write(root + "/gt/000000.png", Labels(1, 2, {0, 1}));
  Write(root + "/size/000000.png", Labels(2, 1, {0, 1}));
  Write(root + "/range/000000.png", Labels(1, 2, {0, 17}));
  Write(root + "/other/000009.png", Labels(1, 2, {0, 1}));
  auto r = RunRoughlabel("evaluate --gt " + root + "/gt --pred " + root + "/size");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("roughlabel evaluate: "), std::string::npos) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find(root + "/size/000000.png"), std::string::npos) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("size mismatch"), std::string::npos) << r.stderr_text;

  r = RunRoughlabel("evaluate --gt " + root + "/gt --pred " + root + "/range");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("value 17"), std::string::npos) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find(root + "/range/000000.png"), std::string::npos);

  r = RunRoughlabel("evaluate --gt " + root + "/gt --pred " + root + "/other");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find(root + "/gt/000000.png has no prediction"), std::string::npos)
      << r.stderr_text;
  r = RunRoughlabel("evaluate --gt " + root + "/gt --pred " + root + "/other --allow_unpaired");
  EXPECT_EQ(r.exit_code, 1);  // nothing left to pair
  EXPECT_NE(r.stderr_text.find("no image pairs"), std::string::npos) << r.stderr_text;

  r = RunRoughlabel("evaluate --gt " + root + "/nope --pred " + root + "/gt");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("not a directory"), std::string::npos) << r.stderr_text;
  r = RunRoughlabel("evaluate --pred " + root + "/gt");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("--gt is required"), std::string::npos) << r.stderr_text;
}

}  // namespace
}  // namespace roughlabel
