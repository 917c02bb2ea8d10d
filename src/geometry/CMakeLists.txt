roughlabel_library(NAME geometry SRCS camera_projection.cc lens_distortion.cc image_rectifier.cc
  stereo_depth.cc
  DEPS roughlabel::core Eigen3::Eigen opencv_core opencv_imgproc opencv_calib3d)
roughlabel_test(NAME geometry_camera_projection_test SRCS camera_projection_test.cc
  DEPS roughlabel::geometry)
roughlabel_test(NAME geometry_lens_distortion_test SRCS lens_distortion_test.cc
  DEPS roughlabel::geometry opencv_calib3d)
roughlabel_test(NAME geometry_image_rectifier_test SRCS image_rectifier_test.cc
  DEPS roughlabel::geometry)
roughlabel_test(NAME geometry_stereo_depth_test SRCS stereo_depth_test.cc
  DEPS roughlabel::geometry)
