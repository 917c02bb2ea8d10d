roughlabel_library(NAME trajectory SRCS dead_reckoning.cc DEPS roughlabel::core)
roughlabel_test(NAME trajectory_dead_reckoning_test SRCS dead_reckoning_test.cc
  DEPS roughlabel::trajectory)
