roughlabel_library(NAME dataset SRCS class_weights.cc crops.cc dataset_plan.cc speed_brackets.cc
  split.cc DEPS roughlabel::core opencv_core)
roughlabel_test(NAME dataset_maths_test SRCS dataset_maths_test.cc DEPS roughlabel::dataset)
roughlabel_test(NAME dataset_plan_test SRCS dataset_plan_test.cc DEPS roughlabel::dataset)
