# io: everything that touches files (bags, rigs, images, clouds, CSV). Every *.cc here except
# *_test.cc is part of the library; each *_test.cc is a test.
roughlabel_split_sources(${CMAKE_CURRENT_SOURCE_DIR} _io_srcs _io_tests)
# PCL reads .pcd/.ply in cloud_io.cc only (third_party_notes/pcl.md).
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
find_package(TIFF REQUIRED)  # deflate float TIFFs (float_tiff.h)
set(_io_private_deps roughlabel::rosbag yaml-cpp TIFF::TIFF ${PCL_LIBRARIES})
roughlabel_library(NAME io SRCS ${_io_srcs}
  DEPS roughlabel::core Eigen3::Eigen opencv_core opencv_imgcodecs opencv_imgproc
  PRIVATE_DEPS ${_io_private_deps})
target_include_directories(roughlabel_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(roughlabel_io PRIVATE ${PCL_DEFINITIONS})
foreach(t IN LISTS _io_tests)
  get_filename_component(name ${t} NAME_WE)
  roughlabel_test(NAME io_${name} SRCS ${t} DEPS roughlabel::io roughlabel::rosbag)
endforeach()
