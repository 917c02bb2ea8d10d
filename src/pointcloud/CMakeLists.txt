# Point-to-plane roughness (thesis §3.2, SPEC §7): pure maths, no files, no PCL.
roughlabel_library(NAME pointcloud SRCS roughness.cc moment_tree.cc
  DEPS roughlabel::core Eigen3::Eigen opencv_core PRIVATE_DEPS Threads::Threads)
roughlabel_test(NAME pointcloud_roughness_test SRCS roughness_test.cc
  DEPS roughlabel::pointcloud)

# PCL's CMake config pulls in VTK, whose VTK::mpi target links MPI::MPI_C; FindMPI only makes
# that target where the C language is enabled, and the project is CXX-only. So enable C here,
# find MPI's C target and make it global: this directory is processed before src/io, which
# finds PCL for cloud_io.cc. TODO(lead): `project(roughlabel ... LANGUAGES C CXX)` plus a
# top-level find_package(PCL) would be the clean fix.
enable_language(C)
find_package(MPI QUIET COMPONENTS C)
if(TARGET MPI::MPI_C)
  set_target_properties(MPI::MPI_C PROPERTIES IMPORTED_GLOBAL TRUE)
endif()

# bench/p2p_bench.cc measures PCL (KdTreeFLANN + computePointNormal) as its baseline. The bench
# targets are created after this directory, so PCL is linked to it at the end of configuration.
function(_roughlabel_link_pcl_to_p2p_bench)
  if(TARGET p2p_bench)
    find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search features)
    target_include_directories(p2p_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_compile_definitions(p2p_bench PRIVATE ${PCL_DEFINITIONS} ROUGHLABEL_HAVE_PCL=1)
    target_link_libraries(p2p_bench PRIVATE ${PCL_LIBRARIES})
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL _roughlabel_link_pcl_to_p2p_bench)
