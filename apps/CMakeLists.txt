# The one binary: `roughlabel <command>`. Each command lives in <command>_command.cc.
file(GLOB _command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cc)
add_executable(roughlabel main.cc flags.cc command_help.cc library_noise.cc ${_command_sources})
target_link_libraries(roughlabel PRIVATE ${ROUGHLABEL_ALL_LIBRARIES} gflags glog::glog
  roughlabel::build_options)
install(TARGETS roughlabel RUNTIME DESTINATION bin)
