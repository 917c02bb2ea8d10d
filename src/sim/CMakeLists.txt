# sim: the pure simulator (world, vehicle, sensors, renderer, truth). No files.
roughlabel_library(NAME sim
  SRCS random.cc drive.cc world.cc vehicle.cc sensors.cc renderer.cc truth.cc simulator.cc footprint.cc
  DEPS roughlabel::core roughlabel::pointcloud Eigen3::Eigen opencv_core Threads::Threads glog::glog)
roughlabel_test(NAME sim_test SRCS sim_test.cc DEPS roughlabel::sim)
roughlabel_test(NAME footprint_test SRCS footprint_test.cc DEPS roughlabel::sim)
