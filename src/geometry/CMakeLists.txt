roughlabel_library(NAME geometry SRCS camera_projection.cc DEPS roughlabel::core Eigen3::Eigen)
roughlabel_test(NAME geometry_camera_projection_test SRCS camera_projection_test.cc
  DEPS roughlabel::geometry)
