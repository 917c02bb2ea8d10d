roughlabel_library(NAME labeling
  SRCS path_projection.cc perspective_labeler.cc plot_axes.cc render.cc parameter_plot.cc
    frame_labeler.cc ablation_plot.cc occlusion.cc
  DEPS roughlabel::core roughlabel::geometry roughlabel::imu roughlabel::evaluation opencv_core
    opencv_imgproc)
roughlabel_test(NAME labeling_path_projection_test SRCS path_projection_test.cc
  DEPS roughlabel::labeling)
roughlabel_test(NAME labeling_perspective_labeler_test SRCS perspective_labeler_test.cc
  DEPS roughlabel::labeling)
roughlabel_test(NAME labeling_render_test SRCS render_test.cc DEPS roughlabel::labeling)
roughlabel_test(NAME labeling_plot_axes_test SRCS plot_axes_test.cc DEPS roughlabel::labeling)
roughlabel_test(NAME labeling_parameter_plot_test SRCS parameter_plot_test.cc
  DEPS roughlabel::labeling opencv_imgcodecs)
roughlabel_test(NAME labeling_frame_labeler_test SRCS frame_labeler_test.cc
  DEPS roughlabel::labeling)
roughlabel_test(NAME labeling_ablation_plot_test SRCS ablation_plot_test.cc
  DEPS roughlabel::labeling)
roughlabel_test(NAME labeling_occlusion_test SRCS occlusion_test.cc DEPS roughlabel::labeling)
