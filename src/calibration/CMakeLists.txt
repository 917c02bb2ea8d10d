roughlabel_library(NAME calibration
  SRCS propagation.cc calibrator.cc calibration_graph.cc calibration_factors.cc
       calibration_solve.cc warm_start.cc prior_cost.cc synthetic.cc time_offset_search.cc features.cc
       keyframes.cc ground_plane.cc sensor_noise.cc affine_patch.cc preintegration.cc
       session_front_end.cc frame_carry.cc
  DEPS roughlabel::core Ceres::ceres Eigen3::Eigen ${OpenCV_LIBS})
target_include_directories(roughlabel_calibration PUBLIC ${OpenCV_INCLUDE_DIRS})
roughlabel_test(NAME calibration_cost_functions_test SRCS cost_functions_test.cc
  DEPS roughlabel::calibration)
roughlabel_test(NAME calibration_frame_carry_test SRCS frame_carry_test.cc
  DEPS roughlabel::calibration)
roughlabel_test(NAME calibration_calibrator_test SRCS calibrator_test.cc
  DEPS roughlabel::calibration)
roughlabel_test(NAME calibration_front_end_test SRCS front_end_test.cc
  DEPS roughlabel::calibration)
roughlabel_test(NAME calibration_sensor_noise_test SRCS sensor_noise_test.cc
  DEPS roughlabel::calibration)
roughlabel_test(NAME calibration_affine_patch_test SRCS affine_patch_test.cc
  DEPS roughlabel::calibration)
roughlabel_test(NAME calibration_preintegration_test SRCS preintegration_test.cc
  DEPS roughlabel::calibration)
roughlabel_test(NAME calibration_session_front_end_test SRCS session_front_end_test.cc
  DEPS roughlabel::calibration)
roughlabel_test(NAME calibration_motion_model_test SRCS motion_model_test.cc
  DEPS roughlabel::calibration)
roughlabel_test(NAME calibration_options_test SRCS calibration_options_test.cc
  DEPS roughlabel::calibration)
