roughlabel_library(NAME evaluation SRCS confusion.cc metrics.cc calibration_consistency.cc
  terrain_separation.cc ablation_table.cc footprint.cc felt_footprint.cc range_confusion.cc
  DEPS roughlabel::core opencv_core)
roughlabel_test(NAME evaluation_metrics_test SRCS metrics_test.cc DEPS roughlabel::evaluation)
roughlabel_test(NAME evaluation_calibration_consistency_test SRCS calibration_consistency_test.cc
  DEPS roughlabel::evaluation)
roughlabel_test(NAME evaluation_terrain_separation_test SRCS terrain_separation_test.cc
  DEPS roughlabel::evaluation)
roughlabel_test(NAME evaluation_ablation_table_test SRCS ablation_table_test.cc
  DEPS roughlabel::evaluation)
roughlabel_test(NAME evaluation_footprint_test SRCS footprint_test.cc DEPS roughlabel::evaluation)
roughlabel_test(NAME evaluation_range_confusion_test SRCS range_confusion_test.cc
  DEPS roughlabel::evaluation)
roughlabel_test(NAME evaluation_felt_footprint_test SRCS felt_footprint_test.cc
  DEPS roughlabel::evaluation)
