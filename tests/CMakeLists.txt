# GoogleTest main shared by every test (initialises glog quietly).
add_library(roughlabel_test_main STATIC test_main.cc test_util.cc)
target_include_directories(roughlabel_test_main PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(roughlabel_test_main PUBLIC GTest::gtest glog::glog roughlabel::core
  PRIVATE roughlabel::build_options)
target_compile_definitions(roughlabel_test_main PRIVATE
  ROUGHLABEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# End-to-end tests: each tests/*_e2e_test.cc runs the `roughlabel` binary and/or pipelines.
file(GLOB _e2e CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_e2e_test.cc)
foreach(src IN LISTS _e2e)
  get_filename_component(name ${src} NAME_WE)
  roughlabel_test(NAME ${name} SRCS ${src} DEPS ${ROUGHLABEL_ALL_LIBRARIES})
  add_dependencies(${name} roughlabel)
endforeach()
