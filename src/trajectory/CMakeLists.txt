roughlabel_library(NAME trajectory SRCS dead_reckoning.cc stream_check.cc DEPS roughlabel::core)
roughlabel_test(NAME trajectory_dead_reckoning_test SRCS dead_reckoning_test.cc
  DEPS roughlabel::trajectory)
roughlabel_test(NAME trajectory_stream_check_test SRCS stream_check_test.cc
  DEPS roughlabel::trajectory)
