roughlabel_library(NAME core SRCS status.cc
  DEPS Eigen3::Eigen glog::glog)
roughlabel_test(NAME core_status_test SRCS status_test.cc DEPS roughlabel::core)
