// Hand-computed metrics for tiny label images (thesis §5.1, SPEC §12).
#include "roughlabel/evaluation/metrics.h"

#include <gtest/gtest.h>

#include "roughlabel/evaluation/confusion.h"

namespace roughlabel::evaluation {
namespace {

cv::Mat Labels(int rows, int cols, std::initializer_list<int> values) {
  cv::Mat m(rows, cols, CV_8UC1);
  auto it = values.begin();
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m.at<uint8_t>(r, c) = static_cast<uint8_t>(*it++);
  return m;
}

EvaluationMetrics Evaluate(const cv::Mat& gt, const cv::Mat& pred, ConfusionOptions options = {}) {
  ConfusionMatrix matrix(options.num_classes);
  auto counts = AccumulateConfusion(gt, pred, options, &matrix);
  EXPECT_TRUE(counts.ok()) << counts.status().message();
  return ComputeMetrics(matrix);
}

TEST(MetricsTest, HandComputedWithAbsentClassAndIgnoredPixel) {
  // gt   0 0 1      pred 0 1 1
  //      1 2 4           0 2 3   (4 = no information: ignored, so the 3 there is not counted)
  const cv::Mat gt = Labels(2, 3, {0, 0, 1, 1, 2, 4});
  const cv::Mat pred = Labels(2, 3, {0, 1, 1, 0, 2, 3});
  ConfusionMatrix matrix(4);
  auto counts = AccumulateConfusion(gt, pred, {}, &matrix);
  ASSERT_TRUE(counts.ok());
  EXPECT_EQ(counts->pixels, 5);
  EXPECT_EQ(counts->correct, 3);
  EXPECT_EQ(counts->ignored, 1);
  const EvaluationMetrics m = ComputeMetrics(matrix);
  EXPECT_EQ(m.pixels, 5);
  EXPECT_EQ(m.confusion[0][0], 1);
  EXPECT_EQ(m.confusion[0][1], 1);
  EXPECT_EQ(m.confusion[1][0], 1);
  EXPECT_EQ(m.confusion[1][1], 1);
  EXPECT_EQ(m.confusion[2][2], 1);
  EXPECT_EQ(m.confusion[3][3], 0);
  EXPECT_DOUBLE_EQ(*m.global_accuracy, 3.0 / 5.0);
  // Class accuracies 1/2, 1/2, 1/1; class 3 has no ground truth.
  EXPECT_DOUBLE_EQ(*m.class_average_accuracy, (0.5 + 0.5 + 1.0) / 3.0);
  // IoU_0 = 1 / (2 + 2 - 1), IoU_1 = 1 / (2 + 2 - 1), IoU_2 = 1 / (1 + 1 - 1).
  EXPECT_DOUBLE_EQ(*m.classes[0].iou, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(*m.classes[1].iou, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(*m.classes[2].iou, 1.0);
  EXPECT_TRUE(m.classes[3].absent);
  EXPECT_FALSE(m.classes[3].iou.has_value());
  EXPECT_FALSE(m.classes[3].accuracy.has_value());
  EXPECT_DOUBLE_EQ(*m.mean_iou, (1.0 / 3.0 + 1.0 / 3.0 + 1.0) / 3.0);
  EXPECT_DOUBLE_EQ(*m.confusion_normalized[0][1], 0.5);
  EXPECT_DOUBLE_EQ(*m.confusion_normalized[2][2], 1.0);
  EXPECT_FALSE(m.confusion_normalized[3][0].has_value());
  const std::string report = FormatMetricsReport(m);
  EXPECT_NE(report.find("absent"), std::string::npos) << report;
  EXPECT_NE(report.find("0.60000"), std::string::npos) << report;
}

TEST(MetricsTest, UnpredictedLabeledPixelsCountAsWrong) {
  // gt 0 0   pred 0 4
  //    1 1        4 0
  const cv::Mat gt = Labels(2, 2, {0, 0, 1, 1});
  const cv::Mat pred = Labels(2, 2, {0, 4, 4, 0});
  EvaluationMetrics m = Evaluate(gt, pred);
  EXPECT_EQ(m.pixels, 4);
  EXPECT_EQ(m.unpredicted, 2);
  EXPECT_DOUBLE_EQ(*m.global_accuracy, 0.25);
  EXPECT_DOUBLE_EQ(*m.class_average_accuracy, (0.5 + 0.0) / 2.0);
  // t_0 = 2 (one unpredicted), column 0 = 2: IoU_0 = 1 / (2 + 2 - 1); IoU_1 = 0 / (2 + 0 - 0).
  EXPECT_DOUBLE_EQ(*m.classes[0].iou, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(*m.classes[1].iou, 0.0);
  EXPECT_DOUBLE_EQ(*m.mean_iou, 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(*m.confusion_normalized[0][0], 0.5);
  EXPECT_DOUBLE_EQ(*m.confusion_normalized[1][0], 0.5);  // rows need not sum to 1

  ConfusionOptions skip;
  skip.skip_unpredicted = true;
  m = Evaluate(gt, pred, skip);
  EXPECT_EQ(m.pixels, 2);
  EXPECT_DOUBLE_EQ(*m.global_accuracy, 0.5);
  EXPECT_DOUBLE_EQ(*m.classes[0].iou, 1.0 / 2.0);  // 1 / (1 + 2 - 1)
  EXPECT_DOUBLE_EQ(*m.classes[1].iou, 0.0);
  EXPECT_DOUBLE_EQ(*m.mean_iou, 0.25);
}

TEST(MetricsTest, ClassOnlyPredictedHasZeroIouAndNoAccuracy) {
  const cv::Mat gt = Labels(1, 2, {0, 0});
  const cv::Mat pred = Labels(1, 2, {0, 3});
  const EvaluationMetrics m = Evaluate(gt, pred);
  EXPECT_TRUE(m.classes[1].absent);
  EXPECT_TRUE(m.classes[2].absent);
  EXPECT_FALSE(m.classes[3].absent);
  EXPECT_FALSE(m.classes[3].accuracy.has_value());
  EXPECT_DOUBLE_EQ(*m.classes[3].iou, 0.0);
  EXPECT_DOUBLE_EQ(*m.class_average_accuracy, 0.5);
  EXPECT_DOUBLE_EQ(*m.classes[0].iou, 0.5);  // 1 / (2 + 1 - 1)
  EXPECT_DOUBLE_EQ(*m.mean_iou, 0.25);
}

TEST(MetricsTest, AllIgnoredImageGivesNoMetricsNotNaN) {
  const cv::Mat gt(3, 3, CV_8UC1, cv::Scalar(4));
  const cv::Mat pred(3, 3, CV_8UC1, cv::Scalar(1));
  const EvaluationMetrics m = Evaluate(gt, pred);
  EXPECT_EQ(m.pixels, 0);
  EXPECT_FALSE(m.global_accuracy.has_value());
  EXPECT_FALSE(m.class_average_accuracy.has_value());
  EXPECT_FALSE(m.mean_iou.has_value());
  for (const ClassMetrics& c : m.classes) EXPECT_TRUE(c.absent);
  EXPECT_NE(FormatMetricsReport(m).find("Global Acc -"), std::string::npos);
}

TEST(MetricsTest, ReproducesThesisTable54AllPredictedClassZero) {
  // "SegNet Adam" of Table 5.4 predicts class 0 everywhere: global acc = class-0 share 0.7924,
  // class avg acc = (1 + 0 + 0 + 0) / 4 = 0.25, mean IoU = 0.7924 / 4 = 0.1981.
  ConfusionMatrix matrix(4);
  matrix.Add(0, 0, 7924);
  matrix.Add(1, 0, 1000);
  matrix.Add(2, 0, 1000);
  matrix.Add(3, 0, 76);
  const EvaluationMetrics m = ComputeMetrics(matrix);
  EXPECT_NEAR(*m.global_accuracy, 0.7924, 1e-12);
  EXPECT_NEAR(*m.class_average_accuracy, 0.25, 1e-12);
  EXPECT_NEAR(*m.mean_iou, 0.1981, 1e-12);
  const std::string table = FormatComparisonTable({"SegNet Adam"}, {m});
  EXPECT_NE(table.find("0.79240"), std::string::npos) << table;
  EXPECT_NE(table.find("0.19810"), std::string::npos) << table;
}

TEST(MetricsTest, AccumulatesOverImagesAndSixteenBit) {
  ConfusionMatrix matrix(4);
  cv::Mat gt16(1, 2, CV_16UC1), pred16(1, 2, CV_16UC1);
  gt16.at<uint16_t>(0, 0) = 2;
  gt16.at<uint16_t>(0, 1) = 3;
  pred16.at<uint16_t>(0, 0) = 2;
  pred16.at<uint16_t>(0, 1) = 2;
  ASSERT_TRUE(AccumulateConfusion(gt16, pred16, {}, &matrix).ok());
  ASSERT_TRUE(AccumulateConfusion(Labels(1, 1, {3}), Labels(1, 1, {3}), {}, &matrix).ok());
  EXPECT_EQ(matrix.count(2, 2), 1);
  EXPECT_EQ(matrix.count(3, 2), 1);
  EXPECT_EQ(matrix.count(3, 3), 1);
  EXPECT_EQ(matrix.Total(), 3);
}

TEST(MetricsTest, CustomIgnoreValue) {
  // --num_classes 5 --ignore 255: the no-information class 4 is scored like any other.
  ConfusionOptions options;
  options.num_classes = 5;
  options.ignore_value = 255;
  const EvaluationMetrics m =
      Evaluate(Labels(1, 3, {4, 4, 255}), Labels(1, 3, {4, 0, 255}), options);
  EXPECT_EQ(m.pixels, 2);
  EXPECT_DOUBLE_EQ(*m.classes[4].accuracy, 0.5);
}

TEST(MetricsTest, BadInputsAreErrorsThatLeaveTheMatrixUntouched) {
  ConfusionMatrix matrix(4);
  auto r = AccumulateConfusion(Labels(1, 2, {0, 0}), Labels(2, 1, {0, 0}), {}, &matrix);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("size mismatch"), std::string::npos);

  r = AccumulateConfusion(Labels(1, 2, {0, 7}), Labels(1, 2, {0, 0}), {}, &matrix);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("ground truth has value 7 at pixel (x=1, y=0)"),
            std::string::npos)
      << r.status().message();

  r = AccumulateConfusion(Labels(1, 2, {0, 1}), Labels(1, 2, {0, 9}), {}, &matrix);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("prediction has value 9"), std::string::npos);

  r = AccumulateConfusion(cv::Mat(2, 2, CV_8UC3, cv::Scalar(0)), Labels(2, 2, {0, 0, 0, 0}), {},
                          &matrix);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("single-channel"), std::string::npos);
  EXPECT_EQ(matrix.Total(), 0);

  EXPECT_FALSE(CheckClassImage(Labels(1, 2, {0, 5}), 4, 4, "label").ok());
  EXPECT_TRUE(CheckClassImage(Labels(1, 2, {0, 4}), 4, 4, "label").ok());
  EXPECT_TRUE(CheckClassImage(Labels(1, 2, {0, 255}), 4, 255, "label").ok());
}

}  // namespace
}  // namespace roughlabel::evaluation
