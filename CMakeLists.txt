cmake_minimum_required(VERSION 3.18)
# C is enabled only because PCL's CMake config pulls in VTK, whose MPI target needs FindMPI's
# C component (third_party_notes/pcl.md); every roughlabel source is C++.
project(roughlabel VERSION 0.1.0 LANGUAGES C CXX)

# Tests are on by default (CTest's BUILD_TESTING); benchmarks are built with them.
include(CTest)
option(ROUGHLABEL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROUGHLABEL_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)
# libFuzzer targets in fuzz/ (clang only; scripts/fuzz.sh configures a build-fuzz directory).
option(ROUGHLABEL_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(glog REQUIRED)
find_package(gflags REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs video features2d calib3d)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
include(RoughlabelRosbag)  # defines roughlabel::rosbag (Debian's rosbag_storage + quirks)
include(RoughlabelHelpers)  # roughlabel_library(), roughlabel_test()

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(src)
add_subdirectory(apps)
if(ROUGHLABEL_FUZZ)
  add_subdirectory(fuzz)
endif()
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(ROUGHLABEL_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: benchmarks are not built")
  endif()
endif()
