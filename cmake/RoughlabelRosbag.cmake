# roughlabel::rosbag — Debian 12's rosbag_storage as one imported target.
# Quirk (third_party_notes/rosbag_storage.md): Debian's rosbag/bag.h includes pluginlib for
# its encryption plugins, whose headers live in non-standard include dirs. We wrap the
# libraries and those include dirs here once instead of using the catkin config.
find_path(ROSBAG_INCLUDE_DIR rosbag/bag.h REQUIRED)
find_path(SENSOR_MSGS_INCLUDE_DIR sensor_msgs/Image.h REQUIRED)
set(_rl_ros_libs rosbag_storage roscpp_serialization rostime cpp_common console_bridge roslz4)
set(_rl_ros_paths)
foreach(lib IN LISTS _rl_ros_libs)
  find_library(ROUGHLABEL_LIB_${lib} NAMES ${lib} REQUIRED)
  list(APPEND _rl_ros_paths ${ROUGHLABEL_LIB_${lib}})
endforeach()
find_package(Boost REQUIRED COMPONENTS filesystem)
set(_rl_plugin_dirs)
foreach(dir pluginlib class_loader rcpputils rcutils ament_index_cpp)
  if(NOT EXISTS /usr/include/${dir})
    message(FATAL_ERROR "roughlabel::rosbag needs /usr/include/${dir}: run scripts/install_deps.sh")
  endif()
  list(APPEND _rl_plugin_dirs /usr/include/${dir})
endforeach()
add_library(roughlabel::rosbag INTERFACE IMPORTED)
set_target_properties(roughlabel::rosbag PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${ROSBAG_INCLUDE_DIR};${SENSOR_MSGS_INCLUDE_DIR}"
  INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_rl_plugin_dirs}"
  INTERFACE_LINK_LIBRARIES "${_rl_ros_paths};Boost::filesystem")
target_include_directories(roughlabel::rosbag SYSTEM INTERFACE ${_rl_plugin_dirs})
