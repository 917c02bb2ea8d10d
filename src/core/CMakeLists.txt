roughlabel_library(NAME core SRCS status.cc options_check.cc parallel.cc random.cc
  DEPS Eigen3::Eigen glog::glog PRIVATE_DEPS Threads::Threads)
roughlabel_test(NAME core_status_test SRCS status_test.cc DEPS roughlabel::core)
roughlabel_test(NAME core_options_check_test SRCS options_check_test.cc DEPS roughlabel::core)
roughlabel_test(NAME core_parallel_test SRCS parallel_test.cc DEPS roughlabel::core)
