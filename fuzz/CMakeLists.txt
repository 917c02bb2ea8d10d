# libFuzzer targets (ROUGHLABEL_FUZZ=ON, clang): one per reader group. scripts/fuzz.sh builds
# and runs them; each target's seed corpus is fuzz/corpus/<target>/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ROUGHLABEL_FUZZ needs clang: configure with CC=clang CXX=clang++")
endif()
set(ROUGHLABEL_FUZZ_TARGETS rig_yaml cloud csv ros_msg)
foreach(name IN LISTS ROUGHLABEL_FUZZ_TARGETS)
  add_executable(${name}_fuzz ${name}_fuzz.cc)
  # The io internals (src/io/*.h) are what the targets exercise.
  target_include_directories(${name}_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/src/io)
  target_link_libraries(${name}_fuzz PRIVATE roughlabel::io roughlabel::rosbag
                        roughlabel::build_options)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzz_targets)
foreach(name IN LISTS ROUGHLABEL_FUZZ_TARGETS)
  add_dependencies(fuzz_targets ${name}_fuzz)
endforeach()
