roughlabel_library(NAME evaluation SRCS confusion.cc metrics.cc
  DEPS roughlabel::core opencv_core)
roughlabel_test(NAME evaluation_metrics_test SRCS metrics_test.cc DEPS roughlabel::evaluation)
