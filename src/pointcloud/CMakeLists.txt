# Point-to-plane roughness (thesis §3.2, SPEC §7): pure maths, no files, no PCL.
roughlabel_library(NAME pointcloud SRCS roughness.cc moment_tree.cc depth_fusion.cc
  DEPS roughlabel::core Eigen3::Eigen opencv_core PRIVATE_DEPS Threads::Threads)
roughlabel_test(NAME pointcloud_roughness_test SRCS roughness_test.cc
  DEPS roughlabel::pointcloud)
roughlabel_test(NAME pointcloud_depth_fusion_test SRCS depth_fusion_test.cc
  DEPS roughlabel::pointcloud)
